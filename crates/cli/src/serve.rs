//! `candor serve`: the service (candor-serve) with its sessions, rosbridge
//! endpoint and REST API; and `candor serve token`, its access tokens.

use std::net::SocketAddr;
use std::path::PathBuf;

use candor_agent::store::{default_path, UserStore};
use candor_serve::{create_token, Role, ServeConfig};

use crate::knowledge::bundled_dir;

/// `candor serve`'s arguments: run the service, or manage its tokens.
#[derive(clap::Args, Debug)]
#[command(args_conflicts_with_subcommands = true)]
pub struct ServeArgs {
    #[command(subcommand)]
    command: Option<ServeCommand>,
    #[command(flatten)]
    run: RunArgs,
}

/// What `candor serve` runs with.
#[derive(clap::Args, Debug)]
struct RunArgs {
    /// Where the HTTP API and the session WebSocket listen.
    #[arg(long, default_value = "127.0.0.1:7878")]
    listen: SocketAddr,
    /// Where the rosbridge v2 endpoint listens (path `/`), if at all.
    #[arg(long)]
    rosbridge: Option<SocketAddr>,
    /// A case sessions may open, as NAME=FILE; repeat for more.
    #[arg(long = "case", value_name = "NAME=FILE")]
    cases: Vec<String>,
    /// The user database: a file (default: $XDG_DATA_HOME/candor/users.db) or a postgres:// URL.
    #[arg(long)]
    db: Option<PathBuf>,
    /// The knowledge folder (default: the bundled one); the domain is its `pill-sorting/`.
    #[arg(long)]
    knowledge: Option<PathBuf>,
    /// Where uploaded cases are kept (default: `cases/` beside the default database).
    #[arg(long)]
    uploads: Option<PathBuf>,
    /// Worker threads for the agent (default: one per core).
    #[arg(long, default_value_t = 0)]
    workers: usize,
}

#[derive(clap::Subcommand, Debug)]
enum ServeCommand {
    /// The service's access tokens.
    #[command(subcommand)]
    Token(TokenCommand),
}

#[derive(clap::Subcommand, Debug)]
enum TokenCommand {
    /// Make a token; it is printed alone on the last line, and only its hash is kept.
    Create {
        /// robot (opens sessions), caregiver (reads and manages people) or admin (tokens and people).
        #[arg(long)]
        role: String,
        /// A person the token is assigned to; repeat for more.
        #[arg(long = "person")]
        people: Vec<String>,
        /// The user database (as for `candor serve`).
        #[arg(long)]
        db: Option<PathBuf>,
    },
    /// Revoke a token, by the token or its id.
    Revoke {
        /// The token, or its id (the number after `candor_`).
        token: String,
        /// The user database.
        #[arg(long)]
        db: Option<PathBuf>,
    },
    /// List the tokens: id, role, people, and whether revoked.
    List {
        /// The user database.
        #[arg(long)]
        db: Option<PathBuf>,
    },
}

type CmdResult = Result<(), Box<dyn std::error::Error>>;

fn database(db: Option<PathBuf>) -> Result<PathBuf, Box<dyn std::error::Error>> {
    match db {
        Some(db) => Ok(db),
        None => {
            Ok(default_path().ok_or("no --db given and neither XDG_DATA_HOME nor HOME is set")?)
        }
    }
}

/// Runs `candor serve` or one of its subcommands.
pub fn run(args: ServeArgs) -> CmdResult {
    match args.command {
        Some(ServeCommand::Token(command)) => token(command),
        None => serve(args.run),
    }
}

fn token(command: TokenCommand) -> CmdResult {
    match command {
        TokenCommand::Create { role, people, db } => {
            let role = Role::parse(&role)
                .ok_or_else(|| format!("--role is robot, caregiver or admin, not {role:?}"))?;
            if role != Role::Admin && people.is_empty() {
                return Err(format!("a {} token needs at least one --person", role.name()).into());
            }
            let mut store = UserStore::open(database(db)?)?;
            let token = create_token(&mut store, role, &people)?;
            let assigned = if people.is_empty() {
                String::new()
            } else {
                format!(" for {}", people.join(", "))
            };
            println!(
                "a {} token{assigned}; keep it, it is not shown again:",
                role.name()
            );
            println!("{token}");
            Ok(())
        }
        TokenCommand::Revoke { token, db } => {
            let id = token
                .parse::<i64>()
                .ok()
                .or_else(|| {
                    token
                        .strip_prefix("candor_")?
                        .split('_')
                        .next()?
                        .parse()
                        .ok()
                })
                .ok_or_else(|| format!("{token:?} is neither a token nor a token id"))?;
            let mut store = UserStore::open_existing(database(db)?)?;
            if store.revoke_token(id)? {
                println!("revoked token {id}");
                Ok(())
            } else {
                Err(format!("no token {id} in force").into())
            }
        }
        TokenCommand::List { db } => {
            let store = UserStore::open_existing(database(db)?)?;
            for token in store.tokens()? {
                let state = if token.revoked.is_some() {
                    " (revoked)"
                } else {
                    ""
                };
                println!(
                    "{} {} [{}]{state}",
                    token.id,
                    token.role,
                    token.people.join(", ")
                );
            }
            Ok(())
        }
    }
}

fn serve(args: RunArgs) -> CmdResult {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    tracing_subscriber::fmt()
        .with_env_filter(filter)
        .with_writer(std::io::stderr)
        .init();
    let mut cases = Vec::new();
    for case in &args.cases {
        let (name, file) = case
            .split_once('=')
            .ok_or_else(|| format!("--case is NAME=FILE, not {case:?}"))?;
        let file = PathBuf::from(file);
        if !file.is_file() {
            return Err(format!("--case {name}: no file {}", file.display()).into());
        }
        cases.push((name.to_owned(), file));
    }
    let db = database(args.db)?;
    let upload_dir = match args.uploads {
        Some(dir) => dir,
        None => default_path()
            .and_then(|p| p.parent().map(|d| d.join("cases")))
            .ok_or("no --uploads given and neither XDG_DATA_HOME nor HOME is set")?,
    };
    let config = ServeConfig {
        listen: args.listen,
        rosbridge: args.rosbridge,
        cases,
        upload_dir,
        db,
        knowledge_dir: bundled_dir(args.knowledge.as_deref()).join("pill-sorting"),
        workers: args.workers,
    };
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let shutdown = async {
            stop_signal().await;
            // A second signal ends the process at once.
            tokio::spawn(async {
                stop_signal().await;
                eprintln!("candor serve: second stop signal, exiting now");
                std::process::exit(143);
            });
        };
        candor_serve::serve(
            config,
            |bound| {
                let ros = bound
                    .rosbridge
                    .map(|r| format!(", rosbridge on ws://{r}/"))
                    .unwrap_or_default();
                eprintln!("candor serve: listening on http://{}{ros}", bound.listen);
            },
            shutdown,
        )
        .await
    })?;
    Ok(())
}

/// SIGTERM or SIGINT.
async fn stop_signal() {
    use tokio::signal::unix::{signal, SignalKind};
    let (Ok(mut term), Ok(mut int)) = (
        signal(SignalKind::terminate()),
        signal(SignalKind::interrupt()),
    ) else {
        // Without signal handlers the service runs until killed.
        std::future::pending::<()>().await;
        return;
    };
    tokio::select! {
        _ = term.recv() => {}
        _ = int.recv() => {}
    }
}
