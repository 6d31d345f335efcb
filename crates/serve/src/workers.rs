//! The worker threads that run the agent. The agent's work is CPU-bound
//! and its sessions stay on one thread (they are not `Send`), so each
//! session lives on the worker its id hashes to, and the async side sends
//! it jobs and awaits the replies. One connection waits for each reply
//! before it sends the next event, so a session's actions come back in order.

use std::collections::HashMap;
use std::hash::{DefaultHasher, Hash, Hasher};
use std::path::PathBuf;
use std::sync::{mpsc, Mutex, PoisonError, RwLock};
use std::thread::JoinHandle;

use candor_agent::{Action, AgentError};
use tokio::sync::oneshot;

use crate::mind::{open_session, AgentSession, Compartment, LoadedMind};

/// A job for the worker that holds (or will hold) a session.
enum Job {
    Open {
        id: String,
        person: String,
        case: PathBuf,
        reply: oneshot::Sender<Result<(), AgentError>>,
    },
    Line {
        id: String,
        text: String,
        reply: oneshot::Sender<Option<Vec<Action>>>,
    },
    Organizer {
        id: String,
        reply: oneshot::Sender<Option<(Vec<Compartment>, String)>>,
    },
    Close {
        id: String,
    },
    /// Runs a closure on a live session (`None` when there is none), on its worker.
    Visit {
        id: String,
        visit: LiveVisit,
    },
    /// Opens a session that is not kept, runs a closure on it, and drops it.
    Fresh {
        person: String,
        case: PathBuf,
        visit: FreshVisit,
    },
}

/// What a `Visit` job runs on a live session.
type LiveVisit = Box<dyn FnOnce(Option<&mut AgentSession>) + Send>;

/// What a `Fresh` job runs on the session it opens.
type FreshVisit = Box<dyn FnOnce(Result<&mut AgentSession, AgentError>) + Send>;

/// The pool of worker threads.
pub struct Workers {
    /// Each worker's queue; emptied when the pool stops.
    senders: RwLock<Vec<mpsc::Sender<Job>>>,
    threads: Mutex<Vec<JoinHandle<()>>>,
}

/// The worker pool has stopped (the service is shutting down).
#[derive(Debug, thiserror::Error)]
#[error("the service is shutting down")]
pub struct Stopped;

impl Workers {
    /// Starts `count` workers (at least one) that open sessions with `mind`.
    pub fn start(count: usize, mind: &LoadedMind) -> std::io::Result<Workers> {
        let mut senders = Vec::new();
        let mut threads = Vec::new();
        for n in 0..count.max(1) {
            let (tx, rx) = mpsc::channel();
            let mind = mind.clone();
            let thread = std::thread::Builder::new()
                .name(format!("candor-worker-{n}"))
                .spawn(move || work(&mind, rx))?;
            senders.push(tx);
            threads.push(thread);
        }
        Ok(Workers {
            senders: RwLock::new(senders),
            threads: Mutex::new(threads),
        })
    }

    fn send(&self, id: &str, job: Job) -> Result<(), Stopped> {
        let senders = self.senders.read().unwrap_or_else(PoisonError::into_inner);
        if senders.is_empty() {
            return Err(Stopped);
        }
        let mut hasher = DefaultHasher::new();
        id.hash(&mut hasher);
        let n = (hasher.finish() % senders.len() as u64) as usize;
        senders[n].send(job).map_err(|_| Stopped)
    }

    /// Opens session `id` for `person` on the case file `case`.
    pub async fn open(
        &self,
        id: &str,
        person: &str,
        case: PathBuf,
    ) -> Result<Result<(), AgentError>, Stopped> {
        let (reply, answer) = oneshot::channel();
        self.send(
            id,
            Job::Open {
                id: id.to_owned(),
                person: person.to_owned(),
                case,
                reply,
            },
        )?;
        answer.await.map_err(|_| Stopped)
    }

    /// Hands session `id` one event line; `None` when there is no such session.
    pub async fn line(&self, id: &str, text: String) -> Result<Option<Vec<Action>>, Stopped> {
        let (reply, answer) = oneshot::channel();
        self.send(
            id,
            Job::Line {
                id: id.to_owned(),
                text,
                reply,
            },
        )?;
        answer.await.map_err(|_| Stopped)
    }

    /// Session `id`'s organizer, as compartments and as a drawing.
    pub async fn organizer(&self, id: &str) -> Result<Option<(Vec<Compartment>, String)>, Stopped> {
        let (reply, answer) = oneshot::channel();
        self.send(
            id,
            Job::Organizer {
                id: id.to_owned(),
                reply,
            },
        )?;
        answer.await.map_err(|_| Stopped)
    }

    /// What `f` makes of live session `id` (of `None` when there is no
    /// such session), run on the session's worker.
    pub async fn visit<T: Send + 'static>(
        &self,
        id: &str,
        f: impl FnOnce(Option<&mut AgentSession>) -> T + Send + 'static,
    ) -> Result<T, Stopped> {
        let (reply, answer) = oneshot::channel();
        let visit = Box::new(move |session: Option<&mut AgentSession>| {
            let _ = reply.send(f(session));
        });
        self.send(
            id,
            Job::Visit {
                id: id.to_owned(),
                visit,
            },
        )?;
        answer.await.map_err(|_| Stopped)
    }

    /// What `f` makes of a session opened for `person` on the case file
    /// `case` and not kept (or of why it did not open).
    pub async fn fresh<T: Send + 'static>(
        &self,
        person: &str,
        case: PathBuf,
        f: impl FnOnce(Result<&mut AgentSession, AgentError>) -> T + Send + 'static,
    ) -> Result<T, Stopped> {
        let (reply, answer) = oneshot::channel();
        let visit = Box::new(move |session: Result<&mut AgentSession, AgentError>| {
            let _ = reply.send(f(session));
        });
        let job = Job::Fresh {
            person: person.to_owned(),
            case,
            visit,
        };
        self.send(person, job)?;
        answer.await.map_err(|_| Stopped)
    }

    /// Ends session `id`.
    pub fn close(&self, id: &str) {
        let _ = self.send(id, Job::Close { id: id.to_owned() });
    }

    /// Lets every worker finish the jobs it has, then stops them.
    pub fn stop(&self) {
        self.senders
            .write()
            .unwrap_or_else(PoisonError::into_inner)
            .clear();
        let threads =
            std::mem::take(&mut *self.threads.lock().unwrap_or_else(PoisonError::into_inner));
        for thread in threads {
            let _ = thread.join();
        }
    }
}

fn work(mind: &LoadedMind, jobs: mpsc::Receiver<Job>) {
    let mut sessions: HashMap<String, AgentSession> = HashMap::new();
    for job in jobs {
        match job {
            Job::Open {
                id,
                person,
                case,
                reply,
            } => {
                let opened = open_session(mind, &person, &case).map(|session| {
                    sessions.insert(id, session);
                });
                let _ = reply.send(opened);
            }
            Job::Line { id, text, reply } => {
                let actions = sessions.get_mut(&id).map(|s| s.handle_line(&text));
                let _ = reply.send(actions);
            }
            Job::Organizer { id, reply } => {
                let state = sessions.get(&id).map(|s| (s.organizer(), s.drawing()));
                let _ = reply.send(state);
            }
            Job::Close { id } => {
                sessions.remove(&id);
            }
            Job::Visit { id, visit } => visit(sessions.get_mut(&id)),
            Job::Fresh {
                person,
                case,
                visit,
            } => match open_session(mind, &person, &case) {
                Ok(mut session) => visit(Ok(&mut session)),
                Err(error) => visit(Err(error)),
            },
        }
    }
}
