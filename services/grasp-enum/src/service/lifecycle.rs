//! A job's life on this shard besides its enumeration: admission (on the admission
//! thread), acceptance or refusal, the operator's cancel, resuming after a restart, and
//! failure for good (marked in the store, never resumed).
use std::sync::atomic::Ordering;
use std::time::Duration;

use pingrip_wire::pipeline::{JobEvent, JobPhase};
use pingrip_wire::{ErrorCode, ErrorResponse};
use tracing::{debug, error, info, warn};

use super::state::JobState;
use super::{GraspEnum, ToAdmit};
use crate::admission::{Admitted, Refusal, admit};

impl GraspEnum {
    /// Why nothing may run for `job` any more (failed for good, cancelled), if so.
    pub(super) fn abandoned(&self, job: u64) -> Option<String> {
        if let Some(reason) = self.store.failure(job) {
            return Some(format!("job {job} failed: {}", reason.trim()));
        }
        self.store
            .is_cancelled(job)
            .then(|| format!("job {job} was cancelled"))
    }

    /// Stops the running job if another shard (or an operator) abandoned it meanwhile.
    pub(super) fn stop_if_abandoned(&mut self) {
        let Some(job) = self.work.first(JobState::is_current) else {
            return;
        };
        if self.work.is(job, |s| matches!(s, JobState::Dropping)) || self.abandoned(job).is_none() {
            return;
        }
        info!(job, "the job was abandoned elsewhere; stopping it");
        let _ = self.store.clear_pending(job, self.shard);
        let _ = self.store.end_attempt(job, self.shard);
        self.drop_work(job);
    }

    /// Drops this shard's work on `job` before it is published: waiting or enumerated
    /// by its admission at once, on the worker at the worker's next check of the stop
    /// flag (its result is then dropped). One on the admission thread is dropped when
    /// its estimate comes back (the job is abandoned by then, or refused).
    pub(super) fn drop_work(&mut self, job: u64) {
        match self.work.get(job) {
            Some(JobState::ToAdmit { .. } | JobState::Queued(_) | JobState::Ready(_)) => {
                self.work.remove(job);
            }
            Some(JobState::Running) => {
                self.stop.store(true, Ordering::Relaxed);
                self.work.set(job, JobState::Dropping);
            }
            _ => {}
        }
    }

    /// Starts the admission of a new job's share on the admission thread: its estimate
    /// (the prepared part, the work plan, a sample of its units) may take seconds for a
    /// large part, which the loop must not spend away from its heartbeat.
    pub(super) fn admit(&mut self, pending: ToAdmit) {
        let job = pending.job;
        let threads = self.pool.current_num_threads();
        let sample = Duration::from_millis(self.cfg.admission_sample_ms);
        let (shards, budget) = ((self.shard, self.shards), self.cfg.budget());
        let started = self.admission.start("admit", move || {
            let meta = &pending.stored.meta;
            let r = admit(
                &pending.stored.part,
                &meta.gripper,
                shards,
                &budget,
                sample,
                threads,
            );
            (pending, r)
        });
        if let Err(e) = started {
            self.work.remove(job);
            let msg = format!("cannot start the admission thread: {e}");
            self.rejected(job, ErrorResponse::new(ErrorCode::Internal, &msg));
        }
    }

    /// A job's share was estimated: admitted, it is queued (started at once if the
    /// shard is idle, overlapping the store writes), stored and acknowledged; refused,
    /// it is marked failed in the store so that no other shard works on it, and the
    /// submitter gets the reason with the estimate.
    pub(super) fn admitted(&mut self, pending: ToAdmit, result: Result<Admitted, Refusal>) {
        let ToAdmit { job, stored, bytes } = pending;
        // Out of admission: queued below, or dropped.
        self.work.remove(job);
        if self.abandoned(job).is_some() {
            debug!(job, "a job cancelled during its admission dropped");
            return;
        }
        match result {
            Ok(a) => {
                debug!(
                    job,
                    grasps = a.estimate.grasps,
                    seconds = a.estimate.seconds,
                    mib = a.estimate.bytes >> 20,
                    ms = a.took.as_millis() as u64,
                    "admitted"
                );
                let meta = stored.meta.clone();
                self.work
                    .insert(job, JobState::Queued(Some((stored, Box::new(a)))));
                self.start_next();
                match self.store_job(job, &meta, &bytes) {
                    Ok(()) => self.accepted(job),
                    Err(e) => self.rejected(job, e),
                }
            }
            Err(refusal) => {
                let why = refusal.to_string();
                // Stored without a pending mark, so that `pingrip jobs` names it.
                let recorded = self
                    .store
                    .write_job(job, &stored.meta, &bytes)
                    .and_then(|()| self.store.mark_failed(job, &why));
                if let Err(e) = recorded {
                    warn!(job, error = %e, "cannot record the refused job as failed");
                }
                self.rejected(job, ErrorResponse::new(ErrorCode::BadRequest, &why));
            }
        }
    }

    /// Acknowledges a stored job.
    pub(super) fn accepted(&self, job: u64) {
        info!(job, "job accepted");
        let ev = self.event(JobPhase::Accepted, job);
        self.events.send(ev);
    }

    /// Refuses a job (invalid, over the budget, abandoned, or its storing failed): its
    /// work here is dropped and the submitter gets `err`.
    pub(super) fn rejected(&mut self, job: u64, err: ErrorResponse) {
        warn!(job, error = %err.message, "job rejected");
        self.drop_work(job);
        let mut ev = self.event(JobPhase::Failed, job);
        ev.error = err;
        self.events.send(ev);
    }

    /// Stops and abandons `job` on an operator's request, and answers: `Cancelled`
    /// (`count` 1 if this shard was working on it), or `Failed` naming why not.
    pub(super) fn cancel(&mut self, job: u64) {
        let queued = self.work.is(job, JobState::is_waiting);
        let running = self.work.is(job, JobState::is_current);
        // A published shard whose file is still to be written owes nothing to cancel.
        let published = self.work.is(job, JobState::is_published) || self.store.is_built(job);
        let owes = queued || running || (self.store.is_pending(job, self.shard) && !published);
        let refusal = if owes {
            None
        } else if !self.store.job_dir(job).is_dir() {
            Some((
                ErrorCode::NotFound,
                format!("job {job} is not in the store"),
            ))
        } else if let Some(why) = self.abandoned(job) {
            Some((ErrorCode::BadRequest, why))
        } else {
            let shard = self.shard;
            Some((
                ErrorCode::BadRequest,
                format!("job {job} is finished on grasp-enum/{shard} (its shard is published)"),
            ))
        };
        if let Some((code, why)) = refusal {
            let mut ev = self.event(JobPhase::Failed, job);
            ev.error = ErrorResponse::new(code, &why);
            return self.events.send(ev);
        }
        self.drop_work(job);
        let store = &self.store;
        let recorded = store
            .mark_cancelled(job, "cancelled by an operator")
            .and_then(|()| store.clear_pending(job, self.shard))
            .and_then(|()| store.end_attempt(job, self.shard));
        if let Err(e) = recorded {
            warn!(job, error = %e, "cannot record the cancel in the store");
        }
        info!(job, running, "job cancelled");
        let mut ev = self.event(JobPhase::Cancelled, job);
        ev.count = u32::from(running);
        self.events.send(ev);
    }

    /// At start: the jobs this shard owes, less those that failed for good or were
    /// cancelled. Whether the previous process died during one of them is settled when
    /// it is started again ([`Self::start_next`]).
    pub(super) fn resume_pending(&mut self) {
        let shard = self.shard;
        for job in self.store.pending_jobs(shard) {
            if let Some(why) = self.abandoned(job) {
                debug!(job, why, "not resuming an abandoned job");
                let _ = self.store.clear_pending(job, shard);
                continue;
            }
            self.work.insert(job, JobState::Queued(None));
        }
        let jobs = self.work.all(|s| matches!(s, JobState::Queued(_)));
        if !jobs.is_empty() {
            info!(?jobs, "resuming unfinished jobs of this shard");
        }
    }

    /// Marks `job` failed for good with `why`, stops owing it and reports it.
    pub(super) fn fail_for_good(&mut self, job: u64, code: ErrorCode, why: &str) {
        error!(job, reason = why, "job failed for good; it is not resumed");
        let store = &self.store;
        let recorded = store
            .mark_failed(job, why)
            .and_then(|()| store.clear_pending(job, self.shard))
            .and_then(|()| store.end_attempt(job, self.shard));
        if let Err(e) = recorded {
            warn!(job, error = %e, "cannot record the failure in the store");
        }
        let mut ev = self.event(JobPhase::Failed, job);
        ev.error = ErrorResponse::new(code, why);
        self.events.send(ev);
    }

    /// Tells the submitter how far this share's enumeration is: a `Progress` event with
    /// its part of the job's estimated work done, in parts per million.
    pub(super) fn report_progress(&self, job: u64) {
        let Some(ppm) = self.progress.parts_per_million() else {
            return;
        };
        let mut ev = self.event(JobPhase::Progress, job);
        ev.count = ppm;
        ev.total = pingrip_wire::pipeline::PROGRESS_WHOLE;
        self.events.send(ev);
    }

    /// An event of this shard.
    pub(super) fn event(&self, phase: JobPhase, job: u64) -> JobEvent {
        let mut ev = JobEvent::new(phase, job);
        ev.wire = ev.wire.with_shard(self.shard, self.shards);
        ev
    }
}
