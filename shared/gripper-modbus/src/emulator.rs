//! A device emulator: serves the register map ([`crate::registers`]) over Modbus TCP
//! from a [`SimulatedGripper`], so the whole stack runs as against a motion controller.
//! It speaks functions 3 (read holding registers) and 16 (write multiple registers).
//!
//! It behaves as a controller does in time: a write of `COMMAND` is answered at once
//! and the command runs on the emulator's controller thread, `STATUS` shows it moving
//! until it has ended, then `ACK` takes its sequence number. `HEARTBEAT` advances every
//! control period on a clock of its own. Each client connection is served on its own
//! thread, so a second connection can read the status or write `ESTOP` while a motion
//! runs. For tests it can drop a connection once ([`Emulator::drop_connection_after`])
//! and raise a device fault ([`Emulator::inject_fault`]).

use std::io::{self, Read, Write};
use std::net::{SocketAddr, TcpListener, TcpStream};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::sync::{Arc, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::Duration;

use pingrip_gripper::sim::SimulatedGripper;
use pingrip_gripper::{DeviceError, Fault, GripperDevice, JawLimit};
use pingrip_planner::PinCommand;

use crate::registers::{self as reg, Command, FaultCode, status};

/// A command taken from `COMMAND`, with the client registers as they were then.
#[derive(Debug)]
struct Order {
    seq: u16,
    code: u8,
    params: Vec<u16>,
}

/// The registers, and the sequence number of the last command taken (queued or run).
#[derive(Debug)]
struct Registers {
    words: Vec<u16>,
    taken: u16,
}

/// The controller side: the simulator, the fault it latched itself, the test switch.
#[derive(Debug)]
struct Controller {
    sim: SimulatedGripper,
    grid: u32,
    jaw_speed: f64,
    /// A fault the controller raised (not the simulator), latched until a reset.
    raised: Option<Fault>,
    /// Raise `fault` on the `n`-th motion command from now (1 = the next).
    inject: Option<(usize, Fault)>,
}

/// What every thread of the emulator shares.
#[derive(Debug)]
struct Shared {
    regs: Mutex<Registers>,
    controller: Mutex<Controller>,
    orders: Mutex<Sender<Order>>,
    estop: Arc<AtomicBool>,
    stop: AtomicBool,
    drop_after: AtomicUsize,
}

impl Shared {
    fn regs(&self) -> io::Result<MutexGuard<'_, Registers>> {
        self.regs
            .lock()
            .map_err(|_| io::Error::other("emulator registers poisoned"))
    }
}

/// A running emulator (stops when dropped).
#[derive(Debug)]
pub struct Emulator {
    addr: SocketAddr,
    shared: Arc<Shared>,
    threads: Vec<JoinHandle<()>>,
}

impl Emulator {
    /// Serves `sim` on `addr` (port 0: any free port) for a cell whose jaw moves at up to
    /// `jaw_speed` mm/s. Motions take the simulator's time (its [`Timing`]'s time scale:
    /// 0 ends them at once).
    ///
    /// [`Timing`]: pingrip_gripper::sim::Timing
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
        let estop = sim.estop_handle();
        let mut controller = Controller {
            sim,
            grid,
            jaw_speed,
            raised: None,
            inject: None,
        };
        let mut regs = Registers {
            words: vec![0; reg::SIZE],
            taken: 0,
        };
        controller.publish(&mut regs.words);
        let (tx, rx) = mpsc::channel();
        let shared = Arc::new(Shared {
            regs: Mutex::new(regs),
            controller: Mutex::new(controller),
            orders: Mutex::new(tx),
            estop,
            stop: AtomicBool::new(false),
            drop_after: AtomicUsize::new(usize::MAX),
        });
        let threads = vec![
            spawn(&shared, move |s| serve(listener, s)),
            spawn(&shared, move |s| control(rx, s)),
            spawn(&shared, heartbeat),
        ];
        Ok(Emulator {
            addr,
            shared,
            threads,
        })
    }

    /// Where it listens.
    pub fn addr(&self) -> SocketAddr {
        self.addr
    }

    /// Closes the connection it next reads a request on after `n` more requests, once
    /// (a dropped link, for tests): the request is lost with the connection.
    pub fn drop_connection_after(&self, n: usize) {
        self.shared.drop_after.store(n, Ordering::SeqCst);
    }

    /// Makes the `n`-th motion command from now (1: the next) fail with `fault` raised
    /// by the device, latched until a reset, instead of moving (a drive failure, for
    /// tests).
    pub fn inject_fault(&self, n: usize, fault: Fault) {
        if let Ok(mut c) = self.shared.controller.lock() {
            c.inject = Some((n.max(1), fault));
        }
    }

    /// The part's pose in the simulator (waits for a motion under way to end).
    pub fn pose(&self) -> Option<[f64; 3]> {
        self.shared.controller.lock().ok().map(|c| c.sim.pose())
    }
}

impl Drop for Emulator {
    fn drop(&mut self) {
        self.shared.stop.store(true, Ordering::SeqCst);
        for t in self.threads.drain(..) {
            let _ = t.join();
        }
    }
}

fn spawn(shared: &Arc<Shared>, f: impl FnOnce(&Shared) + Send + 'static) -> JoinHandle<()> {
    let s = Arc::clone(shared);
    std::thread::spawn(move || f(&s))
}

/// Advances `HEARTBEAT` every period until the emulator stops.
fn heartbeat(shared: &Shared) {
    let period = Duration::from_millis(reg::HEARTBEAT_PERIOD_MS);
    while !shared.stop.load(Ordering::SeqCst) {
        std::thread::sleep(period);
        if let Ok(mut r) = shared.regs() {
            let h = &mut r.words[usize::from(reg::HEARTBEAT)];
            *h = h.wrapping_add(1);
        }
    }
}

/// Runs the commands taken, one after the other, until the emulator stops.
fn control(orders: Receiver<Order>, shared: &Shared) {
    while !shared.stop.load(Ordering::SeqCst) {
        let order = match orders.recv_timeout(Duration::from_millis(20)) {
            Ok(o) => o,
            Err(RecvTimeoutError::Timeout) => continue,
            Err(RecvTimeoutError::Disconnected) => return,
        };
        let Ok(mut c) = shared.controller.lock() else {
            return;
        };
        let result = c.run(&order);
        let Ok(mut r) = shared.regs() else {
            return;
        };
        let words = &mut r.words;
        if let Some(reached) = result.reached {
            let s = &mut words[usize::from(reg::STATUS)];
            if reached {
                *s |= status::REACHED;
            } else {
                *s &= !status::REACHED;
            }
        }
        words[usize::from(reg::RESULT)] = result.code as u16;
        words[usize::from(reg::ACK)] = order.seq;
        c.publish(words);
    }
}

/// Accepts connections and serves each on a thread of its own until the emulator stops
/// (the threads are scoped: they end before this returns).
fn serve(listener: TcpListener, shared: &Shared) {
    std::thread::scope(|scope| {
        while !shared.stop.load(Ordering::SeqCst) {
            match listener.accept() {
                Ok((stream, _)) => {
                    scope.spawn(move || {
                        if let Err(e) = connection(stream, shared) {
                            tracing::debug!(error = %e, "emulator: connection ended");
                        }
                    });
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
    });
}

/// Serves one client until it goes, the emulator stops or a planned drop.
fn connection(mut s: TcpStream, shared: &Shared) -> io::Result<()> {
    s.set_nonblocking(false)?;
    s.set_read_timeout(Some(Duration::from_millis(50)))?;
    let mut head = [0u8; 7];
    while !shared.stop.load(Ordering::SeqCst) {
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
        let drop_now = shared
            .drop_after
            .fetch_update(Ordering::SeqCst, Ordering::SeqCst, |n| match n {
                usize::MAX => None,
                0 => Some(usize::MAX),
                n => Some(n - 1),
            })
            .is_ok_and(|n| n == 0);
        if drop_now {
            // The request is lost with the connection.
            tracing::warn!("emulator: dropped the connection (test switch)");
            return Ok(());
        }
        let reply = request(shared, &pdu)?;
        let mut frame = Vec::with_capacity(7 + reply.len());
        frame.extend_from_slice(&head[0..4]);
        frame.extend_from_slice(&((reply.len() + 1) as u16).to_be_bytes());
        frame.push(head[6]);
        frame.extend_from_slice(&reply);
        s.write_all(&frame)?;
    }
    Ok(())
}

/// Answers one PDU (function code and data).
fn request(shared: &Shared, pdu: &[u8]) -> io::Result<Vec<u8>> {
    let word = |i: usize| u16::from_be_bytes([pdu[i], pdu[i + 1]]);
    let exception = |fc: u8, code: u8| vec![fc | 0x80, code];
    let mut r = shared.regs()?;
    Ok(match pdu.first() {
        Some(3) if pdu.len() == 5 => {
            let (addr, n) = (usize::from(word(1)), usize::from(word(3)));
            if n == 0 || n > 125 || addr + n > reg::SIZE {
                return Ok(exception(3, 2));
            }
            let mut out = vec![3, (2 * n) as u8];
            for w in &r.words[addr..addr + n] {
                out.extend_from_slice(&w.to_be_bytes());
            }
            out
        }
        Some(16) if pdu.len() >= 6 => {
            let (addr, n) = (usize::from(word(1)), usize::from(word(3)));
            if n == 0 || n > 123 || addr + n > usize::from(reg::STATUS) || pdu.len() != 6 + 2 * n {
                return Ok(exception(16, 2));
            }
            for k in 0..n {
                r.words[addr + k] = word(6 + 2 * k);
            }
            let estop = usize::from(reg::ESTOP);
            if (addr..addr + n).contains(&estop) && r.words[estop] != 0 {
                // The emergency stop line: the motion under way halts within a control
                // period; the controller latches the stop when it ends.
                r.words[estop] = 0;
                shared.estop.store(true, Ordering::SeqCst);
                r.words[usize::from(reg::STATUS)] |= status::ESTOP | status::FAULT;
                r.words[usize::from(reg::FAULT)] = FaultCode::EmergencyStop as u16;
            }
            if addr == usize::from(reg::COMMAND) {
                take(shared, &mut r);
            }
            vec![16, pdu[1], pdu[2], pdu[3], pdu[4]]
        }
        Some(&fc) => exception(fc, 1),
        None => exception(0, 1),
    })
}

/// Takes the command in `COMMAND` for the controller thread, unless its sequence number
/// was taken already (a client re-sending after a dropped link).
fn take(shared: &Shared, r: &mut Registers) {
    let word = r.words[usize::from(reg::COMMAND)];
    let seq = word >> 8;
    if seq == r.taken || seq == r.words[usize::from(reg::ACK)] {
        return;
    }
    r.taken = seq;
    let code = (word & 0xFF) as u8;
    if matches!(
        Command::from_code(code),
        Some(Command::Home | Command::SetPins | Command::MoveJaw)
    ) {
        r.words[usize::from(reg::STATUS)] |= status::MOVING;
    }
    let order = Order {
        seq,
        code,
        params: r.words[..usize::from(reg::STATUS)].to_vec(),
    };
    if let Ok(tx) = shared.orders.lock() {
        let _ = tx.send(order);
    }
}

/// How a command ended on the controller.
struct Outcome {
    code: FaultCode,
    /// Whether a jaw motion reached its target (`None`: not a jaw motion).
    reached: Option<bool>,
}

impl Controller {
    /// Runs one command on the simulator.
    fn run(&mut self, order: &Order) -> Outcome {
        let p = &order.params;
        let timeout = Duration::from_millis(u64::from(p[usize::from(reg::TIMEOUT)]));
        let command = Command::from_code(order.code);
        let motion = matches!(
            command,
            Some(Command::Home | Command::SetPins | Command::MoveJaw)
        );
        let fail = |code| Outcome {
            code,
            reached: None,
        };
        if motion {
            if self.raised.is_some() {
                return fail(FaultCode::Faulted);
            }
            if let Some((n, fault)) = self.inject {
                if n <= 1 {
                    self.inject = None;
                    self.raised = Some(fault);
                    return fail(fault_code(Some(fault)));
                }
                self.inject = Some((n - 1, fault));
            }
        }
        let result = match command {
            None => Err(FaultCode::Invalid),
            Some(Command::Home) => self.sim.home(timeout).map_err(code),
            Some(Command::SetPins) => {
                let k = self.grid as usize;
                let pins: Vec<PinCommand> = (0..k * k)
                    .filter_map(|i| {
                        let h = p[usize::from(reg::PIN_TARGET) + i];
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
                let target = reg::words_to_mm([p[t], p[t + 1]]);
                let speed = f64::from(p[usize::from(reg::JAW_SPEED)]) / 100.0;
                let force = p[usize::from(reg::JAW_FORCE)];
                let limit = if force == 0 {
                    JawLimit::Position
                } else {
                    JawLimit::Force(f64::from(force))
                };
                let speed = speed.min(self.jaw_speed);
                return match self.sim.move_jaw(target, speed, limit, timeout) {
                    Ok(m) => {
                        // The target came in 0.1 µm steps: within one of them is reached.
                        let step = 1.0 / reg::JAW_UNITS_PER_MM;
                        Outcome {
                            code: FaultCode::None,
                            reached: Some(m.reached || (m.position_mm - target).abs() <= step),
                        }
                    }
                    Err(e) => Outcome {
                        code: code(e),
                        reached: Some(false),
                    },
                };
            }
            Some(Command::EmergencyStop) => self.sim.emergency_stop().map_err(code),
            Some(Command::Reset) => {
                self.raised = None;
                self.sim.reset().map_err(code)
            }
        };
        fail(match result {
            Ok(()) => FaultCode::None,
            Err(c) => c,
        })
    }

    /// Copies the simulator's state into the device registers (a motion has ended:
    /// `MOVING` clears).
    fn publish(&mut self, words: &mut [u16]) {
        let Ok(st) = self.sim.state() else {
            return;
        };
        let fault = self.raised.or(st.fault);
        let mut s = words[usize::from(reg::STATUS)] & status::REACHED;
        if fault.is_some() {
            s |= status::FAULT;
        }
        if fault == Some(Fault::EmergencyStop) {
            s |= status::ESTOP;
        }
        words[usize::from(reg::STATUS)] = s;
        words[usize::from(reg::FAULT)] = fault_code(fault) as u16;
        let [hi, lo] = reg::mm_to_words(st.jaw_mm);
        words[usize::from(reg::JAW_POSITION)] = hi;
        words[usize::from(reg::JAW_POSITION) + 1] = lo;
        words[usize::from(reg::GRID)] = st.grid as u16;
        for (i, mm) in st.pins_mm.iter().enumerate() {
            words[usize::from(reg::PIN_POSITION) + i] =
                (mm * 1000.0).round().clamp(0.0, 65535.0) as u16;
        }
        let pose = usize::from(reg::POSE_VALID);
        words[pose..pose + usize::from(reg::POSE_WORDS)]
            .copy_from_slice(&reg::pose_to_words(self.sim.pose()));
    }
}

/// The register code of a latched fault.
fn fault_code(fault: Option<Fault>) -> FaultCode {
    match fault {
        None => FaultCode::None,
        Some(Fault::Jam) => FaultCode::Jam,
        Some(Fault::Timeout) => FaultCode::Timeout,
        Some(Fault::EmergencyStop) => FaultCode::EmergencyStop,
        Some(Fault::Drive) => FaultCode::Drive,
    }
}

/// The register code of a device error.
fn code(e: DeviceError) -> FaultCode {
    match e {
        DeviceError::Jammed { .. } => FaultCode::Jam,
        DeviceError::Timeout { .. } => FaultCode::Timeout,
        DeviceError::EmergencyStop => FaultCode::EmergencyStop,
        DeviceError::Faulted(_) => FaultCode::Faulted,
        DeviceError::Raised { fault, .. } => fault_code(Some(fault)),
        DeviceError::InvalidCommand(_) | DeviceError::Link(_) => FaultCode::Invalid,
    }
}
