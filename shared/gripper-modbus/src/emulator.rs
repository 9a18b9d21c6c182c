//! A device emulator: serves the register map ([`crate::registers`]) over Modbus TCP
//! from a [`SimulatedGripper`], so the whole stack runs as against a motion controller.
//! It speaks functions 3 (read holding registers) and 16 (write multiple registers);
//! a write that includes `COMMAND` runs the command on the simulator before the reply.

use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

use pingrip_gripper::sim::SimulatedGripper;
use pingrip_gripper::{DeviceError, Fault, GripperDevice, JawLimit};
use pingrip_planner::PinCommand;

use crate::registers::{self as reg, Command, FaultCode, status};

/// The emulated device: its registers and the simulator behind them.
#[derive(Debug)]
struct Device {
    regs: Vec<u16>,
    sim: SimulatedGripper,
    grid: u32,
    jaw_speed: f64,
}

/// A running emulator (stops when dropped).
#[derive(Debug)]
pub struct Emulator {
    addr: SocketAddr,
    stop: Arc<AtomicBool>,
    drop_after: Arc<AtomicUsize>,
    device: Arc<Mutex<Device>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl Emulator {
    /// Serves `sim` on `addr` (port 0: any free port) for a cell whose jaw moves at up to
    /// `jaw_speed` mm/s.
    pub fn start(addr: &str, sim: SimulatedGripper, jaw_speed: f64) -> io::Result<Emulator> {
        let listener = TcpListener::bind(addr)?;
        listener.set_nonblocking(true)?;
        let addr = listener.local_addr()?;
        let mut sim = sim;
        let grid = sim.state().map(|s| s.grid).unwrap_or(0);
        if grid > reg::MAX_GRID {
            return Err(io::Error::new(
                io::ErrorKind::InvalidInput,
                format!(
                    "a {grid}×{grid} grid does not fit the register map (at most {})",
                    reg::MAX_GRID
                ),
            ));
        }
        let mut device = Device {
            regs: vec![0; reg::SIZE],
            sim,
            grid,
            jaw_speed,
        };
        device.publish();
        let device = Arc::new(Mutex::new(device));
        let stop = Arc::new(AtomicBool::new(false));
        let drop_after = Arc::new(AtomicUsize::new(usize::MAX));
        let thread = {
            let (device, stop, drop_after) = (device.clone(), stop.clone(), drop_after.clone());
            std::thread::spawn(move || serve(listener, &device, &stop, &drop_after))
        };
        Ok(Emulator {
            addr,
            stop,
            drop_after,
            device,
            thread: Some(thread),
        })
    }

    /// Where it listens.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Closes the connection after `n` more requests, once (a dropped link, for tests).
    pub fn drop_connection_after(&self, n: usize) {
        self.drop_after.store(n, Ordering::SeqCst);
    }

    /// The part's pose in the simulator.
    pub fn pose(&self) -> Option<[f64; 3]> {
        self.device.lock().ok().map(|d| d.sim.pose())
    }
}

impl Drop for Emulator {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::SeqCst);
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn serve(
    listener: TcpListener,
    device: &Mutex<Device>,
    stop: &AtomicBool,
    drop_after: &AtomicUsize,
) {
    while !stop.load(Ordering::SeqCst) {
        match listener.accept() {
            Ok((stream, _)) => {
                if let Err(e) = connection(stream, device, stop, drop_after) {
                    tracing::debug!(error = %e, "emulator: connection ended");
                }
            }
            Err(e) if e.kind() == io::ErrorKind::WouldBlock => {
                std::thread::sleep(Duration::from_millis(2));
            }
            Err(e) => {
                tracing::warn!(error = %e, "emulator: accept failed");
                std::thread::sleep(Duration::from_millis(10));
            }
        }
    }
}

/// Serves one client until it goes, the emulator stops or a planned drop.
fn connection(
    mut s: TcpStream,
    device: &Mutex<Device>,
    stop: &AtomicBool,
    drop_after: &AtomicUsize,
) -> io::Result<()> {
    s.set_nonblocking(false)?;
    s.set_read_timeout(Some(Duration::from_millis(50)))?;
    let mut head = [0u8; 7];
    while !stop.load(Ordering::SeqCst) {
        match s.read_exact(&mut head) {
            Ok(()) => {}
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut
                ) =>
            {
                continue;
            }
            Err(e) => return Err(e),
        }
        let len = usize::from(u16::from_be_bytes([head[4], head[5]]));
        if !(2..=260).contains(&len) {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                "bad MBAP length",
            ));
        }
        let mut pdu = vec![0u8; len - 1];
        s.set_read_timeout(Some(Duration::from_secs(1)))?;
        s.read_exact(&mut pdu)?;
        s.set_read_timeout(Some(Duration::from_millis(50)))?;
        if drop_after.load(Ordering::SeqCst) == 0 {
            drop_after.store(usize::MAX, Ordering::SeqCst);
            return Ok(()); // the request is lost with the connection
        }
        let _ = drop_after.fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| {
            (n != usize::MAX).then(|| n - 1)
        });
        let reply = {
            let mut d = device
                .lock()
                .map_err(|_| io::Error::other("emulator state poisoned"))?;
            d.request(&pdu)
        };
        let mut frame = Vec::with_capacity(7 + reply.len());
        frame.extend_from_slice(&head[0..4]);
        frame.extend_from_slice(&((reply.len() + 1) as u16).to_be_bytes());
        frame.push(head[6]);
        frame.extend_from_slice(&reply);
        s.write_all(&frame)?;
    }
    Ok(())
}

impl Device {
    /// Answers one PDU (function code and data).
    fn request(&mut self, pdu: &[u8]) -> Vec<u8> {
        let word = |i: usize| u16::from_be_bytes([pdu[i], pdu[i + 1]]);
        let exception = |fc: u8, code: u8| vec![fc | 0x80, code];
        self.regs[usize::from(reg::HEARTBEAT)] =
            self.regs[usize::from(reg::HEARTBEAT)].wrapping_add(1);
        match pdu.first() {
            Some(3) if pdu.len() == 5 => {
                let (addr, n) = (usize::from(word(1)), usize::from(word(3)));
                if n == 0 || n > 125 || addr + n > reg::SIZE {
                    return exception(3, 2);
                }
                let mut out = vec![3, (2 * n) as u8];
                for w in &self.regs[addr..addr + n] {
                    out.extend_from_slice(&w.to_be_bytes());
                }
                out
            }
            Some(16) if pdu.len() >= 6 => {
                let (addr, n) = (usize::from(word(1)), usize::from(word(3)));
                if n == 0
                    || n > 123
                    || addr + n > usize::from(reg::STATUS)
                    || pdu.len() != 6 + 2 * n
                {
                    return exception(16, 2);
                }
                for k in 0..n {
                    self.regs[addr + k] = word(6 + 2 * k);
                }
                if addr == usize::from(reg::COMMAND) {
                    self.command();
                }
                vec![16, pdu[1], pdu[2], pdu[3], pdu[4]]
            }
            Some(&fc) => exception(fc, 1),
            None => exception(0, 1),
        }
    }

    /// Runs the command in `COMMAND` unless its sequence number was already acknowledged.
    fn command(&mut self) {
        let word = self.regs[usize::from(reg::COMMAND)];
        let seq = word >> 8;
        if seq == self.regs[usize::from(reg::ACK)] {
            return;
        }
        let timeout = Duration::from_millis(u64::from(self.regs[usize::from(reg::TIMEOUT)]));
        let result = match Command::from_code((word & 0xFF) as u8) {
            None => Err(FaultCode::Invalid),
            Some(Command::Home) => self.sim.home(timeout).map_err(code),
            Some(Command::SetPins) => {
                let k = self.grid as usize;
                let pins: Vec<PinCommand> = (0..k * k)
                    .filter_map(|i| {
                        let h = self.regs[usize::from(reg::PIN_TARGET) + i];
                        (h != reg::KEEP).then(|| PinCommand {
                            q: (i % k) as i32,
                            r: (i / k) as i32,
                            h: i32::from(h),
                        })
                    })
                    .collect();
                self.sim.set_pins(&pins, timeout).map_err(code)
            }
            Some(Command::MoveJaw) => {
                let t = usize::from(reg::JAW_TARGET);
                let target = reg::words_to_mm([self.regs[t], self.regs[t + 1]]);
                let speed = f64::from(self.regs[usize::from(reg::JAW_SPEED)]) / 100.0;
                let force = self.regs[usize::from(reg::JAW_FORCE)];
                let limit = if force == 0 {
                    JawLimit::Position
                } else {
                    JawLimit::Force(f64::from(force))
                };
                let speed = speed.min(self.jaw_speed);
                self.sim
                    .move_jaw(target, speed, limit, timeout)
                    .map(|m| {
                        let s = &mut self.regs[usize::from(reg::STATUS)];
                        // The target came in 0.1 µm steps: within one of them is reached.
                        let step = 1.0 / reg::JAW_UNITS_PER_MM;
                        if m.reached || (m.position_mm - target).abs() <= step {
                            *s |= status::REACHED;
                        } else {
                            *s &= !status::REACHED;
                        }
                    })
                    .map_err(code)
            }
            Some(Command::EmergencyStop) => self.sim.emergency_stop().map_err(code),
            Some(Command::Reset) => self.sim.reset().map_err(code),
        };
        self.regs[usize::from(reg::RESULT)] = match result {
            Ok(()) => FaultCode::None as u16,
            Err(c) => c as u16,
        };
        self.regs[usize::from(reg::ACK)] = seq;
        self.publish();
    }

    /// Copies the simulator's state into the device registers.
    fn publish(&mut self) {
        let Ok(st) = self.sim.state() else {
            return;
        };
        let mut s = self.regs[usize::from(reg::STATUS)] & status::REACHED;
        if st.moving {
            s |= status::MOVING;
        }
        if st.fault.is_some() {
            s |= status::FAULT;
        }
        if st.fault == Some(Fault::EmergencyStop) {
            s |= status::ESTOP;
        }
        self.regs[usize::from(reg::STATUS)] = s;
        self.regs[usize::from(reg::FAULT)] = match st.fault {
            None => FaultCode::None,
            Some(Fault::Jam) => FaultCode::Jam,
            Some(Fault::Timeout) => FaultCode::Timeout,
            Some(Fault::EmergencyStop) => FaultCode::EmergencyStop,
        } as u16;
        let [hi, lo] = reg::mm_to_words(st.jaw_mm);
        self.regs[usize::from(reg::JAW_POSITION)] = hi;
        self.regs[usize::from(reg::JAW_POSITION) + 1] = lo;
        self.regs[usize::from(reg::GRID)] = st.grid as u16;
        for (i, mm) in st.pins_mm.iter().enumerate() {
            self.regs[usize::from(reg::PIN_POSITION) + i] =
                (mm * 1000.0).round().clamp(0.0, 65535.0) as u16;
        }
    }
}

/// The register code of a device error.
fn code(e: DeviceError) -> FaultCode {
    match e {
        DeviceError::Jammed { .. } => FaultCode::Jam,
        DeviceError::Timeout { .. } => FaultCode::Timeout,
        DeviceError::EmergencyStop => FaultCode::EmergencyStop,
        DeviceError::Faulted(_) => FaultCode::Faulted,
        DeviceError::InvalidCommand(_) | DeviceError::Link(_) => FaultCode::Invalid,
    }
}
