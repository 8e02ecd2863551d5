//! The salsa database that holds the inputs and memoizes everything
//! derived from them. Hosts change inputs through [`crate::AnalysisHost`].

#[salsa::db]
pub trait Db: salsa::Database {}

#[salsa::db]
#[derive(Clone, Default)]
pub struct RootDatabase {
    storage: salsa::Storage<Self>,
}

#[salsa::db]
impl salsa::Database for RootDatabase {}

#[salsa::db]
impl Db for RootDatabase {}

impl RootDatabase {
    /// A database that records every query it executes (not those it
    /// reuses): how tests see what an edit recomputed.
    pub fn logging_executions() -> (Self, ExecutionLog) {
        let log = ExecutionLog::default();
        let entries = log.entries.clone();
        let callback = move |event: salsa::Event| {
            if let salsa::EventKind::WillExecute { database_key } = event.kind {
                let mut entries = entries.lock().unwrap_or_else(|poison| poison.into_inner());
                entries.push(format!("{database_key:?}"));
            }
        };
        let db = RootDatabase {
            storage: salsa::Storage::new(Some(Box::new(callback))),
        };
        (db, log)
    }
}

/// The queries a database executed, as `query_name(Id(..))`, in order.
#[derive(Clone, Default)]
pub struct ExecutionLog {
    entries: std::sync::Arc<std::sync::Mutex<Vec<String>>>,
}

impl ExecutionLog {
    /// The executions since the last call.
    pub fn take(&self) -> Vec<String> {
        let mut entries = self
            .entries
            .lock()
            .unwrap_or_else(|poison| poison.into_inner());
        std::mem::take(&mut *entries)
    }
}
