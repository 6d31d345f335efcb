//! Access tokens: made by `candor serve token create`, kept in the user
//! database only as argon2 hashes, revocable; and what each role may do.
//!
//! A token reads `candor_<id>_<secret>`: the id finds its row, the hash
//! checks the whole token. A token checked once is remembered in memory
//! (argon2 is slow on purpose), but its row is read on every request, so a
//! revoked token stops working at once.

use std::collections::HashMap;
use std::sync::Mutex;

use argon2::password_hash::rand_core::{OsRng, RngCore};
use argon2::password_hash::{PasswordHash, PasswordHasher, PasswordVerifier, SaltString};
use argon2::Argon2;
use candor_agent::store::UserStore;
use candor_agent::AgentError;

/// What a token's holder is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// A robot: opens sessions for the people it is assigned.
    Robot,
    /// A caregiver: reads and manages the people assigned to them.
    Caregiver,
    /// An administrator: manages tokens and people.
    Admin,
}

impl Role {
    /// The role's name: `robot`, `caregiver` or `admin`.
    pub fn name(self) -> &'static str {
        match self {
            Role::Robot => "robot",
            Role::Caregiver => "caregiver",
            Role::Admin => "admin",
        }
    }

    /// The role named `name`.
    pub fn parse(name: &str) -> Option<Role> {
        match name {
            "robot" => Some(Role::Robot),
            "caregiver" => Some(Role::Caregiver),
            "admin" => Some(Role::Admin),
            _ => None,
        }
    }
}

/// Who made a request, by their token.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Caller {
    /// The token's id.
    pub token: i64,
    /// Its role.
    pub role: Role,
    /// The people it is assigned to.
    pub people: Vec<String>,
}

impl Caller {
    /// Whether the caller may run a session (a robot's work) for `person`.
    pub fn may_run(&self, person: &str) -> bool {
        self.role == Role::Robot && self.people.iter().any(|p| p == person)
    }

    /// Whether the caller may read and manage `person`'s data.
    pub fn may_manage(&self, person: &str) -> bool {
        match self.role {
            Role::Admin => true,
            Role::Caregiver => self.people.iter().any(|p| p == person),
            Role::Robot => false,
        }
    }

    /// Whether the caller may see that `person` exists.
    pub fn may_see(&self, person: &str) -> bool {
        self.role == Role::Admin || self.people.iter().any(|p| p == person)
    }
}

/// Why a token was not accepted.
#[derive(Debug, thiserror::Error)]
pub enum AuthError {
    /// No token came with the request.
    #[error("no bearer token: send 'Authorization: Bearer <token>'")]
    Missing,
    /// The token is not one this service made, or it was revoked.
    #[error("the token is not valid (unknown, mistyped or revoked)")]
    Invalid,
    /// The user database could not be read.
    #[error(transparent)]
    Store(#[from] AgentError),
}

/// Checks tokens against the user database.
#[derive(Default)]
pub struct Tokens {
    /// Tokens whose hash has been checked, by their text, with their id.
    checked: Mutex<HashMap<String, i64>>,
}

fn parse_id(token: &str) -> Option<i64> {
    let rest = token.strip_prefix("candor_")?;
    let (id, secret) = rest.split_once('_')?;
    (!secret.is_empty()).then_some(())?;
    id.parse().ok()
}

impl Tokens {
    /// The caller holding `token`; blocking (reads the database, may hash).
    pub fn check(&self, store: &Mutex<UserStore>, token: &str) -> Result<Caller, AuthError> {
        let id = parse_id(token.trim()).ok_or(AuthError::Invalid)?;
        let row = {
            let store = store
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            store.token(id)?
        };
        let row = row
            .filter(|r| r.revoked.is_none())
            .ok_or(AuthError::Invalid)?;
        let known = self
            .checked
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
            .get(token)
            == Some(&id);
        if !known {
            let hash = PasswordHash::new(&row.hash).map_err(|_| AuthError::Invalid)?;
            Argon2::default()
                .verify_password(token.as_bytes(), &hash)
                .map_err(|_| AuthError::Invalid)?;
            self.checked
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner)
                .insert(token.to_owned(), id);
        }
        Ok(Caller {
            token: id,
            role: Role::parse(&row.role).ok_or(AuthError::Invalid)?,
            people: row.people,
        })
    }
}

/// Why a token could not be made.
#[derive(Debug, thiserror::Error)]
pub enum TokenError {
    /// Hashing failed.
    #[error("could not hash the token: {0}")]
    Hash(String),
    /// The user database could not be written.
    #[error(transparent)]
    Store(#[from] AgentError),
}

/// Makes a new token of `role` for `people`, stores its hash, and returns the token.
pub fn create_token(
    store: &mut UserStore,
    role: Role,
    people: &[String],
) -> Result<String, TokenError> {
    let mut secret = [0u8; 24];
    OsRng.fill_bytes(&mut secret);
    let secret: String = secret.iter().map(|b| format!("{b:02x}")).collect();
    let mut token = String::new();
    let mut failure = None;
    store.add_token(role.name(), people, |id| {
        token = format!("candor_{id}_{secret}");
        let salt = SaltString::generate(&mut OsRng);
        match Argon2::default().hash_password(token.as_bytes(), &salt) {
            Ok(hash) => hash.to_string(),
            Err(e) => {
                failure = Some(e.to_string());
                // A hash no token matches: the row stays unusable.
                "!".into()
            }
        }
    })?;
    match failure {
        Some(why) => Err(TokenError::Hash(why)),
        None => Ok(token),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_token_works_until_it_is_revoked_and_its_secret_is_not_stored() {
        let dir = tempfile::tempdir().unwrap();
        let mut store = UserStore::open(dir.path().join("u.db")).unwrap();
        let token = create_token(&mut store, Role::Caregiver, &["ann".into()]).unwrap();
        let id = parse_id(&token).unwrap();
        let row = store.token(id).unwrap().unwrap();
        assert!(row.hash.starts_with("$argon2"), "{}", row.hash);
        assert!(!row.hash.contains(token.rsplit('_').next().unwrap()));
        let store = Mutex::new(store);
        let tokens = Tokens::default();
        let caller = tokens.check(&store, &token).unwrap();
        assert_eq!(caller.role, Role::Caregiver);
        assert!(caller.may_manage("ann") && !caller.may_manage("bob") && !caller.may_run("ann"));
        let last = if token.ends_with('0') { '1' } else { '0' };
        let forged = format!("{}{last}", &token[..token.len() - 1]);
        assert!(matches!(
            tokens.check(&store, &forged),
            Err(AuthError::Invalid)
        ));
        assert!(store.lock().unwrap().revoke_token(id).unwrap());
        assert!(matches!(
            tokens.check(&store, &token),
            Err(AuthError::Invalid)
        ));
        assert!(matches!(
            tokens.check(&store, "nonsense"),
            Err(AuthError::Invalid)
        ));
    }
}
