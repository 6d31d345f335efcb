//! candor-agent
mod error;
pub mod protocol;
pub mod store;
pub use error::AgentError;
