//! Request-response calls of [`Client`]: plans from path-search, plan execution on
//! the actuator.

#[allow(clippy::wildcard_imports)] // the parent module's ports and wire types
use super::*;

/// How long [`Client::plan`] polls for an answer from a spinning replica before it
/// notifies `pingrip/plan` to wake a blocked one (a replica within its spin budget
/// answers in 5–15 µs).
pub const NOTIFY_AFTER: Duration = Duration::from_micros(20);

impl Client {
    /// A plan from node `from` to node `to` of graph `graph` (fewest steps, or
    /// `fastest`: least actuation time). Retries when the answering replicas vanish
    /// (restart); takes the first complete stream when several replicas answer.
    pub fn plan(
        &mut self,
        graph: u64,
        from: u32,
        to: u32,
        fastest: bool,
        timeout: Duration,
    ) -> ClientResult<Vec<PlanStep>> {
        let req = PlanRequest {
            graph_id: graph,
            from_node: from,
            to_node: to,
            fastest: u32::from(fastest),
            reserved: 0,
        };
        self.plan_raw(
            WireHeader::new(MessageKind::PlanRequest, graph),
            req,
            timeout,
        )
    }

    /// [`Client::plan`] with a raw header (tests send malformed ones).
    pub fn plan_raw(
        &mut self,
        header: WireHeader,
        req: PlanRequest,
        timeout: Duration,
    ) -> ClientResult<Vec<PlanStep>> {
        let start = Instant::now();
        loop {
            let mut r = self
                .plan
                .loan_uninit()
                .map_err(iox_err("loan a plan request"))?;
            *r.user_header_mut() = header;
            let pending = r
                .write_payload(req)
                .send()
                .map_err(iox_err("send a plan request"))?;
            // A replica inside its spin budget answers in a few µs without a wake-up:
            // notify (a syscall, and a preemption point on a loaded machine) only when
            // no answer came within `NOTIFY_AFTER`, or at once when this client does
            // not spin that long itself.
            let sent = Instant::now();
            let mut notified = self.spin_budget < 2 * NOTIFY_AFTER;
            if notified {
                let _ = self.plan_notify.notify();
            }
            let plan_notify = &self.plan_notify;
            // Streams of more than one reply slice, per answering replica (rare: a plan
            // longer than `STEPS_PER_REPLY` steps); a one-slice reply is returned as is.
            let mut streams: Vec<(u128, BTreeMap<u32, Vec<PlanStep>>)> = Vec::new();
            let mut polls: u32 = 0;
            let spin_budget = self.spin_budget;
            let result = pingrip_runtime::spin_then_wait(
                self.spin_budget,
                timeout.saturating_sub(start.elapsed()),
                Some(&self.plan_wake),
                || -> ClientResult<Option<Option<ClientResult<Vec<PlanStep>>>>> {
                    if !notified && sent.elapsed() >= NOTIFY_AFTER {
                        notified = true;
                        let _ = plan_notify.notify();
                    }
                    while let Some(resp) =
                        pending.receive().map_err(iox_err("receive a plan reply"))?
                    {
                        let h = resp.user_header();
                        if let Err(e) = h.check(MessageKind::PlanReply) {
                            return Ok(Some(Some(Err(ClientError::from_wire("path-search", e)))));
                        }
                        let (seq, total) = (h.wire.seq, h.wire.total);
                        if total == 1 && seq == 0 {
                            return Ok(Some(Some(Ok(resp.payload().to_vec()))));
                        }
                        let origin = resp.origin().value();
                        let i = match streams.iter().position(|(o, _)| *o == origin) {
                            Some(i) => i,
                            None => {
                                streams.push((origin, BTreeMap::new()));
                                streams.len() - 1
                            }
                        };
                        let s = &mut streams[i].1;
                        s.insert(seq, resp.payload().to_vec());
                        if s.len() as u32 == total && s.keys().copied().eq(0..total) {
                            let steps = std::mem::take(s).into_values().flatten().collect();
                            return Ok(Some(Some(Ok(steps))));
                        }
                    }
                    // Whether the replicas are still there: not on every spin (it reads
                    // the service's connection state), but on every poll once blocking.
                    polls = polls.wrapping_add(1);
                    if (polls.is_multiple_of(64) || start.elapsed() >= spin_budget)
                        && (pending.number_of_server_connections() == 0 || !pending.is_connected())
                    {
                        return Ok(Some(None));
                    }
                    Ok(None)
                },
            )?;
            match result {
                Some(Some(r)) => return r,
                Some(None) if start.elapsed() < timeout => {
                    // Every replica that got the request is gone: ask again.
                    std::thread::sleep(Duration::from_millis(20));
                }
                _ => {
                    return Err(ClientError::Timeout {
                        what: format!(
                            "plan {}→{} of graph {}",
                            req.from_node, req.to_node, req.graph_id
                        ),
                        timeout,
                    });
                }
            }
        }
    }

    /// Executes `steps` (a plan of job `job`) on the actuator; `progress` gets the
    /// gripper state after each step. Retries when the actuator restarts (it resumes
    /// the same plan where it stopped). Returns the state after the last step.
    pub fn execute(
        &mut self,
        job: u64,
        steps: &[PlanStep],
        timeout: Duration,
        mut progress: impl FnMut(&GripperState),
    ) -> ClientResult<GripperState> {
        let start = Instant::now();
        let mut reported = BTreeSet::new();
        loop {
            let r = self
                .exec
                .loan_slice_uninit(steps.len())
                .map_err(iox_err(format!("loan a plan of {} steps", steps.len())))?;
            let mut r = r;
            *r.user_header_mut() = WireHeader::new(MessageKind::Execute, job);
            let pending = r
                .write_from_slice(steps)
                .send()
                .map_err(iox_err("send the plan"))?;
            let _ = self.exec_notify.notify();
            let mut last = None;
            let mut vanished = false;
            while start.elapsed() < timeout {
                while let Some(resp) = pending
                    .receive()
                    .map_err(iox_err("receive execution progress"))?
                {
                    let h = *resp.user_header();
                    h.check(MessageKind::GripperState)
                        .map_err(|e| ClientError::from_wire("actuator", e))?;
                    let state = *resp.payload();
                    if reported.insert(state.step) {
                        progress(&state);
                    }
                    if h.wire.is_last() {
                        last = Some(state);
                    }
                }
                if last.is_some() {
                    break;
                }
                if pending.number_of_server_connections() == 0 || !pending.is_connected() {
                    vanished = true;
                    break;
                }
                let _ = self.exec_wake.timed_wait(|_| {}, Duration::from_millis(5));
            }
            if let Some(s) = last {
                return Ok(s);
            }
            if !vanished || start.elapsed() >= timeout {
                return Err(ClientError::Timeout {
                    what: format!("execution of job {job}"),
                    timeout,
                });
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Halts the gripper at once (the actuator's emergency stop): a plan under way ends
    /// with an error, and none runs until [`Client::resume`]. Returns the gripper's
    /// state once the actuator has stopped it.
    pub fn emergency_stop(&mut self, timeout: Duration) -> ClientResult<GripperState> {
        self.execute_raw(WireHeader::new(MessageKind::EmergencyStop, 0), &[], timeout)
    }

    /// Lifts an emergency stop: the explicit command plans need to run again (a
    /// controller is also reset, clearing a fault it latched). A plan the stop ended,
    /// sent again, resumes after its last completed step.
    pub fn resume(&mut self, timeout: Duration) -> ClientResult<GripperState> {
        self.execute_raw(WireHeader::new(MessageKind::Resume, 0), &[], timeout)
    }

    /// [`Client::execute`] without progress and with a raw header (tests).
    pub fn execute_raw(
        &mut self,
        header: WireHeader,
        steps: &[PlanStep],
        timeout: Duration,
    ) -> ClientResult<GripperState> {
        let mut r = self
            .exec
            .loan_slice_uninit(steps.len())
            .map_err(iox_err("loan a plan"))?;
        *r.user_header_mut() = header;
        let pending = r
            .write_from_slice(steps)
            .send()
            .map_err(iox_err("send the plan"))?;
        let _ = self.exec_notify.notify();
        let start = Instant::now();
        while start.elapsed() < timeout {
            while let Some(resp) = pending
                .receive()
                .map_err(iox_err("receive execution progress"))?
            {
                let h = *resp.user_header();
                h.check(MessageKind::GripperState)
                    .map_err(|e| ClientError::from_wire("actuator", e))?;
                if h.wire.is_last() {
                    return Ok(*resp.payload());
                }
            }
            let _ = self.exec_wake.timed_wait(|_| {}, Duration::from_millis(5));
        }
        Err(ClientError::Timeout {
            what: "execution".into(),
            timeout,
        })
    }
}
