//! A small pool of PostgreSQL connections per database URL, shared by every
//! store the process opens: a thousand sessions need not hold a thousand
//! connections (the server allows about a hundred by default).

use std::collections::HashMap;
use std::sync::{Arc, Condvar, Mutex, OnceLock, PoisonError};

use postgres::{Client, Config, NoTls};

/// Connections one process keeps to one database at most, unless
/// `CANDOR_PG_POOL` says otherwise.
const DEFAULT_SIZE: usize = 16;

/// The connections to one database.
pub(crate) struct Pool {
    config: Config,
    max: usize,
    state: Mutex<State>,
    freed: Condvar,
}

struct State {
    idle: Vec<Client>,
    open: usize,
}

/// A connection taken from the pool; it goes back when dropped.
pub(crate) struct Pooled {
    pool: Arc<Pool>,
    client: Option<Client>,
}

impl std::ops::Deref for Pooled {
    type Target = Client;
    fn deref(&self) -> &Client {
        self.client
            .as_ref()
            .expect("a pooled connection is present until dropped")
    }
}

impl std::ops::DerefMut for Pooled {
    fn deref_mut(&mut self) -> &mut Client {
        self.client
            .as_mut()
            .expect("a pooled connection is present until dropped")
    }
}

impl Drop for Pooled {
    fn drop(&mut self) {
        let mut state = self
            .pool
            .state
            .lock()
            .unwrap_or_else(PoisonError::into_inner);
        match self.client.take() {
            Some(client) if !client.is_closed() => state.idle.push(client),
            _ => state.open -= 1,
        }
        self.pool.freed.notify_one();
    }
}

/// The process's pool for `url`, made on first use.
pub(crate) fn pool_for(url: &str) -> Result<Arc<Pool>, postgres::Error> {
    static POOLS: OnceLock<Mutex<HashMap<String, Arc<Pool>>>> = OnceLock::new();
    let pools = POOLS.get_or_init(Default::default);
    let mut pools = pools.lock().unwrap_or_else(PoisonError::into_inner);
    if let Some(pool) = pools.get(url) {
        return Ok(pool.clone());
    }
    let config: Config = url.parse()?;
    let max = std::env::var("CANDOR_PG_POOL")
        .ok()
        .and_then(|n| n.parse().ok())
        .filter(|&n| n > 0)
        .unwrap_or(DEFAULT_SIZE);
    let pool = Arc::new(Pool {
        config,
        max,
        state: Mutex::new(State {
            idle: Vec::new(),
            open: 0,
        }),
        freed: Condvar::new(),
    });
    pools.insert(url.to_owned(), pool.clone());
    Ok(pool)
}

impl Pool {
    /// An idle connection, a new one while there is room, or the next one freed.
    pub(crate) fn get(self: &Arc<Self>) -> Result<Pooled, postgres::Error> {
        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
        loop {
            if let Some(client) = state.idle.pop() {
                return Ok(Pooled {
                    pool: self.clone(),
                    client: Some(client),
                });
            }
            if state.open < self.max {
                state.open += 1;
                drop(state);
                return match self.connect() {
                    Ok(client) => Ok(Pooled {
                        pool: self.clone(),
                        client: Some(client),
                    }),
                    Err(e) => {
                        let mut state = self.state.lock().unwrap_or_else(PoisonError::into_inner);
                        state.open -= 1;
                        self.freed.notify_one();
                        Err(e)
                    }
                };
            }
            state = self
                .freed
                .wait(state)
                .unwrap_or_else(PoisonError::into_inner);
        }
    }

    fn connect(&self) -> Result<Client, postgres::Error> {
        let mut client = self.config.connect(NoTls)?;
        // A write that meets a lock waits this long, then reports it (and the store retries).
        client.batch_execute("SET lock_timeout = '1s'")?;
        Ok(client)
    }
}
