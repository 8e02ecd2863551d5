//! How many document changes are read but not yet handled. A burst of
//! edits (typing, a paste replayed as many changes) queues one `didChange`
//! each; analysing after every one of them makes the next request wait
//! behind all those analyses. A change handler that sees another change
//! queued behind it applies its edit and leaves the analysis to the last
//! one, so a hover right after a burst waits for one analysis.
//!
//! The count goes up when the transport reads the notification from stdin
//! ([`change_read`], before tower-lsp-server sees it) and down when its
//! handler has finished (this layer), whatever became of it, so a change
//! whose parameters fail to parse cannot leave it counted. Inside a burst
//! (changes read less than [`QUIET`] apart), a handler that finds no
//! change behind it waits that long for one before it analyses, since the
//! pipe delivers a burst in pieces; a lone edit is analysed at once.

use std::future::Future;
use std::pin::Pin;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::task::{Context, Poll};
use std::time::Instant;

use tower::Service;
use tower_lsp_server::jsonrpc::{Request, Response};

static PENDING: AtomicUsize = AtomicUsize::new(0);

/// How long a change handler waits for another change before analysing.
pub const QUIET: std::time::Duration = std::time::Duration::from_millis(15);

/// Whether the last change was read less than [`QUIET`] after the one
/// before it.
static IN_BURST: AtomicBool = AtomicBool::new(false);

static LAST_READ: Mutex<Option<Instant>> = Mutex::new(None);

/// A `didChange` was read from the client.
pub fn change_read() {
    let now = Instant::now();
    let mut last = LAST_READ
        .lock()
        .unwrap_or_else(|poison| poison.into_inner());
    let in_burst = last.is_some_and(|last| now.duration_since(last) < QUIET);
    *last = Some(now);
    IN_BURST.store(in_burst, Ordering::SeqCst);
    PENDING.fetch_add(1, Ordering::SeqCst);
}

/// Whether a change read after the one being handled waits for its turn.
pub fn another_change_queued() -> bool {
    PENDING.load(Ordering::SeqCst) > 1
}

/// Whether the change being handled is the last of its burst: no other
/// is queued now, nor, inside a burst, after [`QUIET`].
pub async fn last_of_burst() -> bool {
    if another_change_queued() {
        return false;
    }
    if !IN_BURST.load(Ordering::SeqCst) {
        return true;
    }
    tokio::time::sleep(QUIET).await;
    !another_change_queued()
}

pub struct CountChanges<S> {
    pub inner: S,
}

impl<S> Service<Request> for CountChanges<S>
where
    S: Service<Request, Response = Option<Response>>,
    S::Future: Send + 'static,
{
    type Response = Option<Response>;
    type Error = S::Error;
    type Future = Pin<Box<dyn Future<Output = Result<Self::Response, Self::Error>> + Send>>;

    fn poll_ready(&mut self, context: &mut Context<'_>) -> Poll<Result<(), Self::Error>> {
        self.inner.poll_ready(context)
    }

    fn call(&mut self, request: Request) -> Self::Future {
        let counted = request.method() == "textDocument/didChange";
        let answer = self.inner.call(request);
        Box::pin(async move {
            let result = answer.await;
            if counted {
                PENDING.fetch_sub(1, Ordering::SeqCst);
            }
            result
        })
    }
}
