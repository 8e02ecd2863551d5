//! `$/cancelRequest` that takes effect. tower-lsp-server runs a
//! notification's handler only when its turn comes, and with one handler at
//! a time (which keeps document changes in order) a cancellation would
//! wait behind the very request it cancels. This layer acts on it as it
//! is read: a request still queued is answered `RequestCancelled` without
//! running, and a running one stops at its next await (the long handlers
//! yield between modules).

use std::collections::HashMap;
use std::future::Future;
use std::pin::Pin;
use std::sync::{Arc, Mutex};
use std::task::{Context, Poll};

use futures::future::{AbortHandle, abortable};
use tower::Service;
use tower_lsp_server::jsonrpc::{Error, Id, Request, Response};

pub struct Cancellable<S> {
    inner: S,
    running: Arc<Mutex<HashMap<Id, AbortHandle>>>,
}

impl<S> Cancellable<S> {
    pub fn new(inner: S) -> Self {
        Cancellable {
            inner,
            running: Arc::default(),
        }
    }
}

impl<S> Service<Request> for Cancellable<S>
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
        if request.method() == "$/cancelRequest"
            && let Some(id) = request
                .params()
                .and_then(|params| params.get("id"))
                .and_then(|id| serde_json::from_value::<Id>(id.clone()).ok())
            && let Some(handle) = lock(&self.running).remove(&id)
        {
            handle.abort();
        }
        let id = request.id().cloned();
        let answer = self.inner.call(request);
        let Some(id) = id else {
            return Box::pin(answer);
        };
        let (answer, handle) = abortable(answer);
        lock(&self.running).insert(id.clone(), handle);
        let running = self.running.clone();
        Box::pin(async move {
            let result = answer.await;
            lock(&running).remove(&id);
            result
                .unwrap_or_else(|_| Ok(Some(Response::from_error(id, Error::request_cancelled()))))
        })
    }
}

fn lock<T>(mutex: &Mutex<T>) -> std::sync::MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(|poison| poison.into_inner())
}
