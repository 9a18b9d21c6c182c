//! [`ModbusGripper`]: the [`GripperDevice`] over Modbus TCP (tokio-modbus, blocking),
//! with an I/O timeout on every request, retries, and a reconnect after a dropped
//! connection that neither loses nor repeats a command (see the sequence numbers in
//! [`crate::registers`]).

use std::net::SocketAddr;
use std::time::{Duration, Instant};

use pingrip_gripper::{DeviceError, DeviceState, Fault, GripperDevice, JawLimit, JawMove};
use pingrip_planner::PinCommand;
use tokio_modbus::client::sync::{self, Reader, Writer};

use crate::registers::{self as reg, Command, FaultCode, status};

/// How the client talks to the device.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkSettings {
    /// Timeout of one request (connect, read or write).
    pub io_timeout: Duration,
    /// Attempts of a request, reconnecting between them.
    pub attempts: u32,
    /// Interval of the status poll while a command runs.
    pub poll: Duration,
}

impl Default for LinkSettings {
    fn default() -> Self {
        LinkSettings {
            io_timeout: Duration::from_millis(500),
            attempts: 5,
            poll: Duration::from_millis(5),
        }
    }
}

/// A gripper behind a Modbus TCP motion controller with the register map of
/// [`crate::registers`].
pub struct ModbusGripper {
    addr: SocketAddr,
    link: LinkSettings,
    ctx: Option<sync::Context>,
    grid: u32,
    seq: u16,
    reconnects: u32,
}

impl std::fmt::Debug for ModbusGripper {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ModbusGripper")
            .field("addr", &self.addr)
            .field("grid", &self.grid)
            .field("seq", &self.seq)
            .field("reconnects", &self.reconnects)
            .finish()
    }
}

fn link(what: &str, e: impl std::fmt::Display) -> DeviceError {
    DeviceError::Link(format!("{what}: {e}"))
}

impl ModbusGripper {
    /// Connects to the device at `addr` and reads its grid and last sequence number. A
    /// motion under way (another client's, or this process's before a restart) is
    /// waited out first, at most the longest motion timeout the map holds: the number
    /// it will acknowledge must not be taken for a new command's.
    pub fn connect(addr: SocketAddr, link_settings: LinkSettings) -> Result<Self, DeviceError> {
        let mut g = ModbusGripper {
            addr,
            link: link_settings,
            ctx: None,
            grid: 0,
            seq: 0,
            reconnects: 0,
        };
        let deadline = Instant::now() + Duration::from_millis(u64::from(u16::MAX));
        while g.read(reg::STATUS, 1)?[0] & status::MOVING != 0 {
            if Instant::now() > deadline {
                return Err(link("connect", "the device stays busy with a motion"));
            }
            std::thread::sleep(g.link.poll);
        }
        let head = g.read(reg::ACK, reg::GRID - reg::ACK + 1)?;
        g.seq = head[0];
        g.grid = u32::from(head[usize::from(reg::GRID - reg::ACK)]);
        if g.grid == 0 || g.grid > reg::MAX_GRID {
            return Err(link(
                "connect",
                format!("the device reports a {0}×{0} grid", g.grid),
            ));
        }
        Ok(g)
    }

    /// Reconnections after a dropped link so far.
    pub fn reconnects(&self) -> u32 {
        self.reconnects
    }

    fn context(&mut self) -> Result<&mut sync::Context, DeviceError> {
        if self.ctx.is_none() {
            let mut c = sync::tcp::connect_with_timeout(self.addr, Some(self.link.io_timeout))
                .map_err(|e| link("connect", e))?;
            c.set_timeout(self.link.io_timeout);
            self.ctx = Some(c);
        }
        self.ctx
            .as_mut()
            .ok_or_else(|| link("connect", "no connection"))
    }

    /// Runs `f` on the connection, reconnecting and retrying on a transport failure.
    fn with_retry<T>(
        &mut self,
        what: &str,
        mut f: impl FnMut(&mut sync::Context) -> tokio_modbus::Result<T>,
    ) -> Result<T, DeviceError> {
        let mut last = String::new();
        for attempt in 0..self.link.attempts.max(1) {
            if attempt > 0 {
                self.reconnects += 1;
                std::thread::sleep(self.link.poll);
            }
            let ctx = match self.context() {
                Ok(c) => c,
                Err(e) => {
                    last = e.to_string();
                    continue;
                }
            };
            match f(ctx) {
                Ok(Ok(v)) => return Ok(v),
                Ok(Err(exception)) => {
                    return Err(link(what, format!("device exception {exception:?}")));
                }
                Err(e) => {
                    tracing::debug!(error = %e, attempt, "modbus request failed; reconnecting");
                    last = e.to_string();
                    self.ctx = None;
                }
            }
        }
        Err(link(
            what,
            format!("{} attempts failed, last: {last}", self.link.attempts),
        ))
    }

    fn read(&mut self, addr: u16, n: u16) -> Result<Vec<u16>, DeviceError> {
        self.with_retry("read", |c| c.read_holding_registers(addr, n))
    }

    fn write(&mut self, addr: u16, words: &[u16]) -> Result<(), DeviceError> {
        self.with_retry("write", |c| c.write_multiple_registers(addr, words))
    }

    /// Sends `command` (after `params` written at their addresses) and waits until the
    /// device acknowledges it, at most `timeout` plus one I/O timeout. A command lost
    /// with a dropped connection is sent again with the same sequence number; one that
    /// arrived is not.
    fn command(
        &mut self,
        command: Command,
        params: &[(u16, Vec<u16>)],
        timeout: Duration,
    ) -> Result<FaultCode, DeviceError> {
        for (addr, words) in params {
            self.write(*addr, words)?;
        }
        let seq = (self.seq + 1) & 0xFF;
        let word = (seq << 8) | command as u16;
        let deadline = Instant::now() + timeout + self.link.io_timeout;
        let mut sent = false;
        loop {
            if !sent {
                // A failed write may still have reached the device: the ACK below tells.
                sent = self.write(reg::COMMAND, &[word]).is_ok();
            }
            let ack = self.read(reg::ACK, 1)?[0];
            if ack == seq {
                self.seq = seq;
                let result = self.read(reg::RESULT, 1)?[0];
                return Ok(FaultCode::from_word(result));
            }
            if Instant::now() > deadline {
                return Err(DeviceError::Timeout {
                    what: format!("{command:?}"),
                    limit: timeout,
                    needed: f64::NAN,
                });
            }
            if sent {
                std::thread::sleep(self.link.poll);
            }
            // Not acknowledged and not sent: send it again (same sequence number).
        }
    }

    fn fault(&mut self, what: String, code: FaultCode, timeout: Duration) -> DeviceError {
        match code {
            FaultCode::Jam => {
                let jaw = self.jaw().unwrap_or(f64::NAN);
                DeviceError::Jammed {
                    what,
                    progress: f64::NAN,
                    jaw_mm: jaw,
                    why: "the device reports a jam".into(),
                }
            }
            FaultCode::Timeout => DeviceError::Timeout {
                what,
                limit: timeout,
                needed: f64::NAN,
            },
            FaultCode::EmergencyStop => DeviceError::EmergencyStop,
            FaultCode::Drive => DeviceError::Raised {
                what,
                fault: Fault::Drive,
            },
            FaultCode::Faulted => match self.state().ok().and_then(|s| s.fault) {
                Some(Fault::EmergencyStop) => DeviceError::EmergencyStop,
                Some(f) => DeviceError::Faulted(f),
                None => DeviceError::Faulted(Fault::Jam),
            },
            FaultCode::Invalid | FaultCode::None => {
                DeviceError::InvalidCommand(format!("{what}: refused by the device"))
            }
        }
    }

    fn jaw(&mut self) -> Result<f64, DeviceError> {
        let w = self.read(reg::JAW_POSITION, 2)?;
        Ok(reg::words_to_mm([w[0], w[1]]))
    }

    fn timeout_word(timeout: Duration) -> u16 {
        timeout.as_millis().min(u128::from(u16::MAX)) as u16
    }
}

/// Writes the `ESTOP` register of the device at `addr` over a connection of its own,
/// with `io_timeout` for the connect and the write: the emergency stop for a caller
/// whose [`ModbusGripper`] is busy with a command (on another thread).
pub fn emergency_stop_line(addr: SocketAddr, io_timeout: Duration) -> Result<(), DeviceError> {
    let mut c = sync::tcp::connect_with_timeout(addr, Some(io_timeout))
        .map_err(|e| link("emergency stop: connect", e))?;
    c.set_timeout(io_timeout);
    match c.write_multiple_registers(reg::ESTOP, &[1]) {
        Ok(Ok(())) => Ok(()),
        Ok(Err(exception)) => Err(link(
            "emergency stop",
            format!("device exception {exception:?}"),
        )),
        Err(e) => Err(link("emergency stop", e)),
    }
}

impl GripperDevice for ModbusGripper {
    fn home(&mut self, timeout: Duration) -> Result<(), DeviceError> {
        let params = [(reg::TIMEOUT, vec![Self::timeout_word(timeout)])];
        match self.command(Command::Home, &params, timeout)? {
            FaultCode::None => Ok(()),
            c => Err(self.fault("home".into(), c, timeout)),
        }
    }

    fn set_pins(&mut self, pins: &[PinCommand], timeout: Duration) -> Result<(), DeviceError> {
        let k = self.grid as i32;
        let mut targets = vec![reg::KEEP; (k * k) as usize];
        for p in pins {
            if !(0..k).contains(&p.q) || !(0..k).contains(&p.r) || !(0..0xFFFF).contains(&p.h) {
                return Err(DeviceError::InvalidCommand(format!(
                    "pin ({}, {}) at {} is off the {k}×{k} plate or out of range",
                    p.q, p.r, p.h
                )));
            }
            targets[(p.r * k + p.q) as usize] = p.h as u16;
        }
        let params = [
            (reg::TIMEOUT, vec![Self::timeout_word(timeout)]),
            (reg::PIN_TARGET, targets),
        ];
        match self.command(Command::SetPins, &params, timeout)? {
            FaultCode::None => Ok(()),
            c => Err(self.fault(format!("set {} pins", pins.len()), c, timeout)),
        }
    }

    fn move_jaw(
        &mut self,
        target_mm: f64,
        speed_mm_s: f64,
        limit: JawLimit,
        timeout: Duration,
    ) -> Result<JawMove, DeviceError> {
        if !(target_mm.is_finite()
            && target_mm >= 0.0
            && speed_mm_s.is_finite()
            && speed_mm_s > 0.0)
        {
            return Err(DeviceError::InvalidCommand(format!(
                "jaw to {target_mm} mm at {speed_mm_s} mm/s"
            )));
        }
        let force = match limit {
            JawLimit::Position => 0,
            JawLimit::Force(n) => n.round().clamp(1.0, 65535.0) as u16,
        };
        let [hi, lo] = reg::mm_to_words(target_mm);
        let speed = (speed_mm_s * 100.0).round().clamp(1.0, 65535.0) as u16;
        let params = [(
            reg::JAW_TARGET,
            vec![hi, lo, speed, force, Self::timeout_word(timeout)],
        )];
        let what = format!("jaw to {target_mm:.3} mm");
        match self.command(Command::MoveJaw, &params, timeout)? {
            FaultCode::None => {
                let s = self.read(reg::STATUS, 1)?[0];
                Ok(JawMove {
                    position_mm: self.jaw()?,
                    reached: s & status::REACHED != 0,
                })
            }
            c => Err(self.fault(what, c, timeout)),
        }
    }

    fn state(&mut self) -> Result<DeviceState, DeviceError> {
        let head = self.read(reg::STATUS, reg::GRID - reg::STATUS + 1)?;
        let n = (self.grid * self.grid) as u16;
        let pins = self.read(reg::PIN_POSITION, n)?;
        let s = head[0];
        let fault = match FaultCode::from_word(head[usize::from(reg::FAULT - reg::STATUS)]) {
            FaultCode::None => None,
            FaultCode::Jam => Some(Fault::Jam),
            FaultCode::Timeout => Some(Fault::Timeout),
            FaultCode::Drive => Some(Fault::Drive),
            FaultCode::EmergencyStop | FaultCode::Invalid | FaultCode::Faulted => {
                Some(Fault::EmergencyStop)
            }
        };
        let j = usize::from(reg::JAW_POSITION - reg::STATUS);
        Ok(DeviceState {
            grid: self.grid,
            pins_mm: pins.iter().map(|&u| f64::from(u) / 1000.0).collect(),
            jaw_mm: reg::words_to_mm([head[j], head[j + 1]]),
            moving: s & status::MOVING != 0,
            fault: if s & status::ESTOP != 0 {
                Some(Fault::EmergencyStop)
            } else {
                fault
            },
        })
    }

    /// Writes the `ESTOP` line, outside the command sequence: it takes effect at once,
    /// also on a command under way.
    fn emergency_stop(&mut self) -> Result<(), DeviceError> {
        self.write(reg::ESTOP, &[1])
    }

    fn reset(&mut self) -> Result<(), DeviceError> {
        self.command(Command::Reset, &[], self.link.io_timeout)
            .map(|_| ())
    }

    /// The pose block, where the device fills it (`POSE_VALID`).
    fn part_pose(&mut self) -> Result<Option<[f64; 3]>, DeviceError> {
        let w = self.read(reg::POSE_VALID, reg::POSE_WORDS)?;
        Ok(reg::words_to_pose(&w))
    }
}
