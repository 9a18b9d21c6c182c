//! The gripper over Modbus TCP: the register map a motion controller serves
//! ([`registers`]), the [`GripperDevice`](pingrip_gripper::GripperDevice) client
//! ([`ModbusGripper`]) and an emulator that serves the map from the simulated gripper
//! ([`emulator::Emulator`]), so the stack can run as it would against hardware.
#![warn(missing_docs)]

pub mod client;
pub mod emulator;
pub mod registers;

pub use client::{LinkSettings, ModbusGripper, emergency_stop_line};
pub use emulator::Emulator;
