//! Handlers the fixture binaries are built from.
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::server::Server;
use pingrip_runtime::{Context, Handler, HandlerResult, Ipc, NoConfig, Setup, Work, service_name};
use tracing::warn;

use crate::{HANG_REQUEST, echo_service};

/// An echo service on [`echo_service`]`(name)`: answers each `u64` request with the same
/// value. With `HANGS = true` a [`HANG_REQUEST`] is answered and then the process stops
/// doing anything (no heartbeat, no answers) but stays alive.
#[derive(Debug)]
pub struct Echo<const HANGS: bool> {
    server: Server<Ipc, u64, (), u64, ()>,
    notifier: Notifier<Ipc>,
}

impl<const HANGS: bool> Handler for Echo<HANGS> {
    type Config = NoConfig;

    fn setup(_: NoConfig, setup: &mut Setup<'_>) -> HandlerResult<Self> {
        let name = echo_service(&setup.config().name);
        let node = setup.node();
        let svc = node
            .service_builder(&service_name(&name)?)
            .request_response::<u64, u64>()
            .max_servers(4)
            .max_clients(8)
            .open_or_create()
            .map_err(|e| format!("open echo service `{name}`: {e:?}"))?;
        let server = svc
            .server_builder()
            .create()
            .map_err(|e| format!("create echo server: {e:?}"))?;
        let notifier = setup.notifier(&name)?;
        setup.wake_on(&name)?;
        Ok(Self { server, notifier })
    }

    fn poll(&mut self, _ctx: &Context<'_>) -> HandlerResult<Work> {
        let mut work = Work::Idle;
        while let Some(req) = self
            .server
            .receive()
            .map_err(|e| format!("receive: {e:?}"))?
        {
            let v = *req.payload();
            req.send_copy(v).map_err(|e| format!("reply: {e:?}"))?;
            work = Work::Busy;
            if let Err(e) = self.notifier.notify() {
                warn!(error = ?e, "echo notify failed");
            }
            if HANGS && v == HANG_REQUEST {
                drop(req);
                warn!("hang requested: going silent forever");
                loop {
                    std::thread::sleep(std::time::Duration::from_secs(3600));
                }
            }
        }
        Ok(work)
    }
}
