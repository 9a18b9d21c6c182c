//! pingrip's system tests, one binary with a module per topic (as iceoryx2's
//! `tests/tests.rs`): one link instead of one per file. Each test runs in its own
//! iceoryx2 domain (`pingrip_tests::harness::TestDomain`), supervisors run as child
//! processes (signals are per process), and services run either as those children or
//! in threads with their own `Shutdown` (no signal handlers), so the tests share this
//! process safely. Support lives in the `pingrip_tests` library, parts and grippers in
//! `pingrip_test_fixtures`.

mod actuator_estop;
mod actuator_modbus;
mod catalog;
mod client_received;
mod faults_bad_input;
mod faults_jobs;
mod faults_kill;
mod faults_lost_batches;
mod layering;
mod pipeline_demo;
mod pipeline_in_process;
mod pipeline_persist;
mod pipeline_plan_published;
mod pipeline_reference;
mod pipeline_shards;
mod restarts;
mod runtime_in_process;
mod status_service;
mod supervision;
mod supervisor_in_process;
