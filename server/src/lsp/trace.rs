//! `$/setTrace` and `$/logTrace`: with tracing on, every message the
//! client sends is followed by a trace of what it was and how long the
//! server took (`verbose` adds whether it was answered with an error).
//! The level starts from `initialize`'s `trace`.

use std::future::Future;
use std::pin::Pin;
use std::sync::Arc;
use std::sync::atomic::{AtomicU8, Ordering};
use std::task::{Context, Poll};
use std::time::Instant;

use tower::Service;
use tower_lsp_server::Client;
use tower_lsp_server::jsonrpc::{Request, Response};
use tower_lsp_server::ls_types::notification::LogTrace;
use tower_lsp_server::ls_types::{LogTraceParams, TraceValue};

/// The trace level, shared by the server and the tracing layer.
#[derive(Clone, Default)]
pub struct TraceLevel(Arc<AtomicU8>);

impl TraceLevel {
    pub fn set(&self, value: TraceValue) {
        let level = match value {
            TraceValue::Off => 0,
            TraceValue::Messages => 1,
            TraceValue::Verbose => 2,
        };
        self.0.store(level, Ordering::Relaxed);
    }

    fn get(&self) -> u8 {
        self.0.load(Ordering::Relaxed)
    }
}

/// The server's service with a trace after each message.
pub struct Traced<S> {
    pub inner: S,
    pub client: Client,
    pub level: TraceLevel,
}

impl<S> Service<Request> for Traced<S>
where
    S: Service<Request, Response = Option<Response>>,
    S::Future: Send + 'static,
    S::Error: Send + 'static,
{
    type Response = Option<Response>;
    type Error = S::Error;
    type Future = Pin<Box<dyn Future<Output = Result<Self::Response, Self::Error>> + Send>>;

    fn poll_ready(&mut self, context: &mut Context<'_>) -> Poll<Result<(), Self::Error>> {
        self.inner.poll_ready(context)
    }

    fn call(&mut self, request: Request) -> Self::Future {
        let method = request.method().to_string();
        let id = request.id().map(ToString::to_string);
        let started = Instant::now();
        let answer = self.inner.call(request);
        let client = self.client.clone();
        let level = self.level.clone();
        Box::pin(async move {
            let response = answer.await;
            let traced = level.get();
            // After `exit` nothing may be sent.
            if traced > 0 && method != "exit" && method != "$/setTrace" {
                let elapsed = started.elapsed().as_secs_f64() * 1000.0;
                let message = match &id {
                    Some(id) => format!("answered `{method}` (request {id}) in {elapsed:.1} ms"),
                    None => format!("handled `{method}` in {elapsed:.1} ms"),
                };
                let verbose = (traced > 1).then(|| match &response {
                    Ok(Some(answer)) if answer.is_error() => {
                        format!("error: {:?}", answer.error())
                    }
                    Ok(Some(_)) => "answered with a result".to_string(),
                    Ok(None) => "a notification: no answer".to_string(),
                    Err(_) => "the server has exited".to_string(),
                });
                client
                    .send_notification::<LogTrace>(LogTraceParams { message, verbose })
                    .await;
            }
            response
        })
    }
}
