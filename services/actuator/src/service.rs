//! The actuator handler: one plan at a time, one step at a time. Each step runs on a
//! thread of its own (the simulated gripper in its scaled time, a controller in real
//! time) and the loop polls for its end, so it keeps heartbeating and answering (an
//! emergency stop, a second client) while the gripper moves. The graphs plans are
//! checked against are [`crate::graphs`].
use std::rc::Rc;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::thread::JoinHandle;

use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::server::Server;
use pingrip_gripper::execute_step;
use pingrip_gripper::sim::SimulatedGripper;
use pingrip_gripper::verify::on_branch;
use pingrip_gripper_modbus::LinkSettings;
use pingrip_planner::Gripper;
use pingrip_planner::{Plan, PlanStep as Step, node_placement};
use pingrip_runtime::{Context, Handler, HandlerResult, Hook, Ipc, Setup, Work, catalog, iox_err};
use pingrip_store::JobStore;
use pingrip_wire::services as names;
use pingrip_wire::{
    ErrorCode, ErrorResponse, GripperState, MessageKind, PlanStep, Pose2, ReplyHeader, WireHeader,
};
use pingrip_wire_convert::steps::from_wire;
use tracing::{debug, error, info, warn};

use crate::ActuatorConfig;
use crate::backend::{Controller, DeviceSpec, StepDone, StepFailure, StepJob};
use crate::device::{self, JobGraph};
use crate::graphs::Graphs;
use crate::journal::{Journal, Progress, plan_hash};
use crate::sim::SimGripper;

type Active =
    iceoryx2::active_request::ActiveRequest<Ipc, [PlanStep], WireHeader, GripperState, ReplyHeader>;

/// A plan being executed.
#[derive(Debug)]
struct Execution {
    active: Active,
    steps: Vec<Step>,
    progress: Progress,
    /// The job's part, gripper and graph.
    job: JobGraph,
    /// Where the steps run.
    run: Run,
}

/// The device of a running plan.
#[derive(Debug)]
enum Run {
    /// The simulated gripper holding the part, in this process, running each step in
    /// its time (scaled) on a thread of its own.
    Simulated {
        /// The device, when no step's thread holds it.
        device: Option<Box<SimulatedGripper>>,
        /// Its emergency stop, which halts a motion within a control period also while
        /// a thread holds the device.
        estop: Arc<AtomicBool>,
        /// The step under way.
        thread: Option<JoinHandle<(Box<SimulatedGripper>, StepDone)>>,
    },
    /// The controller ([`Actuator::controller`]); `started`: the current step was
    /// handed to it; `acquire`: the next step is the first of this run, which first
    /// brings the device to the start node's grasp; `resumed`: the run continues a
    /// journaled plan, whose next step may have ended on the device before the restart.
    Controller {
        started: bool,
        acquire: bool,
        resumed: bool,
    },
}

/// The actuator service (see the crate docs).
#[derive(Debug)]
pub struct Actuator {
    cell: Gripper,
    settle_s: f64,
    /// The motion controller, with `--device modbus://…`.
    controller: Option<Controller>,
    time_scale: f64,
    server: Server<Ipc, [PlanStep], WireHeader, GripperState, ReplyHeader>,
    wake: Notifier<Ipc>,
    state: Publisher<Ipc, GripperState, WireHeader>,
    state_wake: Notifier<Ipc>,
    journal: Journal,
    store: JobStore,
    /// The jobs' graphs, as published or read back.
    graphs: Graphs,
    gripper: SimGripper,
    running: Option<Execution>,
    /// An emergency stop is in force: no plan runs until a resume.
    stopped: bool,
    hook: Hook,
}

impl Handler for Actuator {
    type Config = ActuatorConfig;

    fn setup(cfg: ActuatorConfig, setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let file = cfg.cell()?;
        let cell = file.gripper;
        cell.validate()?;
        let controller = match cfg.device {
            DeviceSpec::Simulated => None,
            DeviceSpec::Modbus(addr) => Some(Controller::new(addr, LinkSettings::default())),
        };
        let node = setup.node();
        let server = catalog::execute(node)?
            .server_builder()
            .create()
            .map_err(iox_err("create execute server"))?;
        let state = catalog::gripper_state(node)?
            .publisher_builder()
            .create()
            .map_err(iox_err("create gripper-state publisher"))?;
        setup.wake_on(names::EXECUTE)?;
        let graphs = Graphs::new(setup)?;
        let config = setup.config();
        let journal = Journal::open(&cfg.common.data_dir, config.instance)?;
        let gripper = journal.read().map(|p| p.gripper).unwrap_or_default();
        let me = Self {
            cell,
            settle_s: file.actuation.settle_s,
            controller,
            time_scale: cfg.time_scale.max(0.0),
            server,
            wake: setup.notifier(names::EXECUTE)?,
            state,
            state_wake: setup.notifier(names::GRIPPER_STATE)?,
            journal,
            store: JobStore::open(&cfg.common.data_dir)?,
            graphs,
            gripper,
            running: None,
            stopped: false,
            hook: Hook::new(
                cfg.common.test_hook_dir.clone(),
                &config.name,
                config.instance,
            ),
        };
        me.publish_state(0, 0, false);
        Ok(me)
    }

    fn poll(&mut self, _ctx: &Context<'_>) -> HandlerResult<Work> {
        let mut work = Work::Idle;
        if self.graphs.receive() {
            work = Work::Busy;
        }
        loop {
            let active = match self.server.receive() {
                Ok(Some(a)) => a,
                Ok(None) => break,
                Err(e) => {
                    error!(error = ?e, "receiving an execute request failed");
                    break;
                }
            };
            work = Work::Busy;
            match active.user_header().message_kind() {
                Some(MessageKind::EmergencyStop) => {
                    self.emergency_stop(&active);
                    continue;
                }
                Some(MessageKind::Resume) => {
                    self.resume(&active);
                    continue;
                }
                _ => {}
            }
            if self.stopped {
                reply_error(
                    &active,
                    ErrorCode::Busy,
                    "emergency stop in force: no plan runs until a resume",
                );
                continue;
            }
            if self.running.is_some() {
                reply_error(
                    &active,
                    ErrorCode::Busy,
                    "the actuator is executing another plan",
                );
                continue;
            }
            match self.start(active) {
                Ok(Some(exec)) => self.running = Some(exec),
                Ok(None) => {}
                Err((active, code, msg)) => {
                    warn!(job = active.user_header().job_id, error = %msg, "plan refused");
                    reply_error(&active, code, &msg);
                }
            }
            self.notify();
        }
        if self.running.is_some() {
            work = self.advance();
        }
        Ok(work)
    }
}

impl Actuator {
    /// The emergency stop: the controller's stop line is written, or the simulated
    /// gripper's stop set, at once; the motion under way halts within a control period
    /// and the step's thread ends with the device's emergency-stop error, which ends the
    /// plan. No plan runs until a resume.
    fn emergency_stop(&mut self, active: &Active) {
        if let Err(e) = active.user_header().check(MessageKind::EmergencyStop) {
            let code = ErrorResponse::from(&e).error_code();
            reply_error(active, code, &e.to_string());
            return;
        }
        self.stopped = true;
        warn!("emergency stop");
        let line = self.controller.as_ref().map(Controller::emergency_stop);
        if let Some(Execution {
            run: Run::Simulated { estop, .. },
            ..
        }) = &self.running
        {
            estop.store(true, Ordering::SeqCst);
        }
        match line {
            Some(Err(e)) => {
                error!(error = %e, "the controller's emergency stop line failed");
                let msg: String = format!("emergency stop: the controller did not take it: {e}")
                    .chars()
                    .map(|c| if c.is_ascii() { c } else { '?' })
                    .collect();
                reply_error(active, ErrorCode::Internal, &msg);
            }
            _ => send_state(active, &self.state_of(0, 0, false), 0, 1),
        }
        self.notify();
    }

    /// The explicit resume after an emergency stop or a device fault: plans run again,
    /// and a controller is reset (its latched stop or fault cleared) before its next
    /// motion.
    fn resume(&mut self, active: &Active) {
        if let Err(e) = active.user_header().check(MessageKind::Resume) {
            let code = ErrorResponse::from(&e).error_code();
            reply_error(active, code, &e.to_string());
            return;
        }
        if self.stopped {
            info!("resumed after the emergency stop");
        }
        if let Some(c) = self.controller.as_mut() {
            c.resume();
        }
        self.stopped = false;
        send_state(active, &self.state_of(0, 0, false), 0, 1);
        self.notify();
    }

    fn notify(&self) {
        if let Err(e) = self.wake.notify() {
            debug!(error = ?e, "execute notify failed");
        }
    }

    /// Validates a plan and starts (or resumes) it.
    #[allow(
        clippy::result_large_err,
        reason = "the request goes back to the caller for the reply"
    )]
    fn start(&mut self, active: Active) -> Result<Option<Execution>, (Active, ErrorCode, String)> {
        let h = *active.user_header();
        if let Err(e) = h.check(MessageKind::Execute) {
            let code = ErrorResponse::from(&e).error_code();
            return Err((active, code, e.to_string()));
        }
        let wire: Vec<PlanStep> = active.payload().to_vec();
        let Some(steps) = wire.iter().map(from_wire).collect::<Option<Vec<_>>>() else {
            return Err((
                active,
                ErrorCode::BadRequest,
                "a plan step has invalid pin counts or heights".into(),
            ));
        };
        let plan = Plan {
            nodes: Vec::new(),
            steps,
            seconds: 0.0,
        };
        if let Err(e) = pingrip_planner::check_limits(&plan, &self.cell) {
            return Err((
                active,
                ErrorCode::BadRequest,
                // The wire message is ASCII.
                format!("plan violates the cell limits: {e}").replace('×', "x"),
            ));
        }
        if let Some(i) = wire.iter().position(|s| {
            ![
                s.open_to,
                s.close_to,
                s.pose_after.x,
                s.pose_after.y,
                s.pose_after.theta,
            ]
            .iter()
            .all(|v| v.is_finite())
        }) {
            let msg = format!("step {i}: a jaw separation or pose value is not a finite number");
            return Err((active, ErrorCode::BadRequest, msg));
        }
        // The plan must come from the job's graph: every step one of its edges.
        let held = self.graphs.get(h.job_id);
        let from_artifact = held.is_none();
        let job = match device::load(&self.store, h.job_id, held) {
            Ok(j) => j,
            Err(e) => return Err((active, e.code(), e.to_string())),
        };
        if from_artifact {
            // Read back once (this actuator restarted since the graph was published):
            // the job's later plans use it as they would the published one.
            self.graphs
                .hold(h.job_id, Rc::clone(&job.graph), job.gripper.clone());
        }
        let mut plan = plan;
        if let Err(e) = device::resolve_nodes(&job, &mut plan.steps)
            .and_then(|()| device::check_against_graph(&job, &plan.steps))
        {
            let msg = format!("plan does not match the job's graph: {e}");
            return Err((active, e.code(), msg));
        }
        let hash = plan_hash(&wire);
        let n = plan.steps.len() as u32;
        let mut resumed = false;
        let mut progress = Progress {
            job: h.job_id,
            plan_hash: hash,
            done: 0,
            steps: n,
            gripper: self.gripper.clone(),
        };
        if let Some(p) = self
            .journal
            .read()
            .filter(|p| p.job == h.job_id && p.plan_hash == hash)
        {
            info!(
                job = h.job_id,
                done = p.done,
                of = n,
                "resuming a plan after a restart"
            );
            progress = p;
            resumed = true;
            if progress.done > 0 {
                // Tell the client where the plan stands before continuing.
                send_state(
                    &active,
                    &self.state_of(h.job_id, progress.done - 1, false),
                    progress.done - 1,
                    n,
                );
            }
        }
        if progress.done >= n {
            if n == 0 {
                send_state(&active, &self.state_of(h.job_id, 0, false), 0, 1);
            }
            return Ok(None);
        }
        let run = if self.controller.is_some() {
            Run::Controller {
                started: false,
                acquire: true,
                resumed,
            }
        } else {
            match device::device_for(
                &job,
                &plan.steps,
                progress.done as usize,
                &progress.gripper,
                self.settle_s,
                self.time_scale,
            ) {
                Ok(device) => Run::Simulated {
                    estop: device.estop_handle(),
                    device: Some(Box::new(device)),
                    thread: None,
                },
                Err(e) => return Err((active, e.code(), e.to_string())),
            }
        };
        info!(
            job = h.job_id,
            steps = n,
            graph = job.graph.table.source(),
            "executing a plan"
        );
        Ok(Some(Execution {
            active,
            steps: plan.steps,
            progress,
            job,
            run,
        }))
    }

    /// Moves the current step on: on the simulated gripper runs it or waits out one
    /// slice of its simulated time, on a controller hands it over or looks whether it
    /// ended. A step that ended is reported.
    fn advance(&mut self) -> Work {
        let Some(exec) = self.running.as_mut() else {
            return Work::Idle;
        };
        let i = exec.progress.done as usize;
        let step = &exec.steps[i];
        let done = match &mut exec.run {
            Run::Simulated { device, thread, .. } => {
                let Some(handle) = thread.take() else {
                    let Some(mut dev) = device.take() else {
                        return Work::Idle;
                    };
                    let (g, step) = (exec.job.gripper.clone(), step.clone());
                    *thread = Some(std::thread::spawn(move || {
                        let result = execute_step(dev.as_mut(), &g, i, &step);
                        // The simulation's angle runs on; the plan's is each grasp's own.
                        let pose = on_branch(dev.pose(), step.pose_after[2]);
                        dev.set_pose(pose);
                        let state = device::record(dev.as_mut(), g.height_step, pose);
                        let result = result.map_err(StepFailure::from);
                        (dev, StepDone { result, state })
                    }));
                    return Work::Pending;
                };
                if !handle.is_finished() {
                    *thread = Some(handle);
                    return Work::Pending;
                }
                match handle.join() {
                    Ok((dev, done)) => {
                        *device = Some(dev);
                        done
                    }
                    Err(_) => StepDone {
                        result: Err(StepFailure::Panicked),
                        state: Ok(self.gripper.clone()),
                    },
                }
            }
            Run::Controller {
                started,
                acquire,
                resumed,
            } => {
                let Some(ctl) = self.controller.as_mut() else {
                    return Work::Idle;
                };
                if !*started {
                    let node = device::start_node(&exec.steps, i);
                    let first = acquire.then(|| {
                        let (pins, close, _) =
                            node_placement(&exec.job.graph.table, &exec.job.gripper, node);
                        (pins.to_vec(), close)
                    });
                    *started = ctl.start(StepJob {
                        index: i,
                        step: step.clone(),
                        gripper: exec.job.gripper.clone(),
                        acquire: first,
                        maybe_done: *acquire && *resumed,
                        before: self.gripper.clone(),
                        reset: false,
                    });
                    *acquire = false;
                    return Work::Pending;
                }
                match ctl.finished() {
                    Some(d) => {
                        *started = false;
                        d
                    }
                    None => return Work::Pending,
                }
            }
        };
        self.step_ended(i, done);
        Work::Busy
    }

    /// Records, journals and reports step `i`, which ended as `done`.
    fn step_ended(&mut self, i: usize, done: StepDone) {
        let Some(exec) = self.running.as_mut() else {
            return;
        };
        match done.state {
            Ok(g) => self.gripper = g,
            Err(e) => error!(error = %e, "reading the gripper failed"),
        }
        if let Err(msg) = done.result {
            // A jam or device fault: stop here, the part stays held where it is.
            let job = exec.progress.job;
            error!(job, step = i, error = %msg, "plan stopped");
            // The wire message is ASCII.
            let msg: String = format!("plan stopped at step {i}: {msg}")
                .chars()
                .map(|c| if c.is_ascii() { c } else { '?' })
                .collect();
            reply_error(&exec.active, ErrorCode::Infeasible, &msg);
            self.running = None;
            self.publish_state(job, i as u32, false);
            self.notify();
            return;
        }
        exec.progress.done += 1;
        exec.progress.gripper = self.gripper.clone();
        if let Err(e) = self.journal.write(&exec.progress) {
            error!(error = %e, "writing the actuator journal failed");
        }
        let (job, done, n) = (exec.progress.job, exec.progress.done, exec.progress.steps);
        let state = self.state_of(job, done - 1, false);
        if let Some(exec) = self.running.as_ref() {
            send_state(&exec.active, &state, done - 1, n);
        }
        self.publish_state(job, done - 1, false);
        self.notify();
        if done == 1 {
            self.hook.point("step");
        }
        if done >= n {
            info!(job, steps = n, "plan executed");
            self.running = None;
        }
    }

    fn state_of(&self, job: u64, step: u32, moving: bool) -> GripperState {
        let [x, y, theta] = self.gripper.pose;
        GripperState {
            wire: WireHeader::new(MessageKind::GripperState, job).with_seq(step, 0),
            step,
            moving: u32::from(moving),
            jaw_opening: self.gripper.jaw,
            pose: Pose2 { x, y, theta },
        }
    }

    fn publish_state(&self, job: u64, step: u32, moving: bool) {
        let s = self.state_of(job, step, moving);
        let sent = self.state.loan_uninit().map(|mut m| {
            *m.user_header_mut() = s.wire;
            m.write_payload(s).send()
        });
        if !matches!(sent, Ok(Ok(_))) {
            warn!(job, step, "publishing the gripper state failed");
        }
        if let Err(e) = self.state_wake.notify() {
            debug!(error = ?e, "gripper-state notify failed");
        }
    }
}

fn send_state(active: &Active, state: &GripperState, step: u32, total: u32) {
    let mut header = ReplyHeader::ok(MessageKind::GripperState, state.wire.job_id);
    header.wire = header.wire.with_seq(step, total);
    let sent = active.loan_uninit().map(|mut r| {
        *r.user_header_mut() = header;
        r.write_payload(*state).send()
    });
    if !matches!(sent, Ok(Ok(()))) {
        warn!(step, "sending step progress failed (client gone?)");
    }
}

fn reply_error(active: &Active, code: ErrorCode, msg: &str) {
    let job = active.user_header().job_id;
    let mut header = ReplyHeader::err(
        MessageKind::GripperState,
        job,
        ErrorResponse::new(code, msg),
    );
    header.wire = header.wire.with_seq(0, 1);
    let sent = active.loan_uninit().map(|mut r| {
        *r.user_header_mut() = header;
        r.write_payload(GripperState::default()).send()
    });
    if !matches!(sent, Ok(Ok(()))) {
        error!(job, "sending an error reply failed");
    }
}
