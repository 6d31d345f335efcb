//! The planner's errors: each names what was wrong and where.

use std::fmt;

/// A place in a domain or problem file.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Span {
    /// The file, or a name such as `<text>` for inline text.
    pub file: String,
    /// Line, from 1.
    pub line: usize,
    /// Column in characters, from 1.
    pub column: usize,
}

impl fmt::Display for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.column)
    }
}

/// Everything that can go wrong when reading, planning or checking.
#[derive(Debug, thiserror::Error)]
pub enum HtnError {
    /// The text is not well-formed.
    #[error("{at}: {message}")]
    Syntax {
        /// Where.
        at: Span,
        /// What is wrong.
        message: String,
    },
    /// A well-formed form that the domain or problem language does not allow.
    #[error("{at}: {message}")]
    Invalid {
        /// Where the form starts.
        at: Span,
        /// What is wrong.
        message: String,
    },
    /// An HDDL or SHOP feature this planner does not implement.
    #[error("{at}: unsupported {feature}")]
    Unsupported {
        /// Where the form starts.
        at: Span,
        /// The feature, by its name in the language.
        feature: String,
    },
    /// A task network names a task with no method and no operator.
    #[error("{at}: undefined task `{task}`")]
    UndefinedTask {
        /// Where it is used.
        at: Span,
        /// The task's name.
        task: String,
    },
    /// A task or operator used with the wrong number of arguments.
    #[error("{at}: `{name}` takes {expected} arguments, given {got}")]
    Arity {
        /// Where it is used.
        at: Span,
        /// The task or operator.
        name: String,
        /// Arguments in its definition.
        expected: usize,
        /// Arguments where it is used.
        got: usize,
    },
    /// An operator effect with a variable bound by neither its head nor its precondition.
    #[error("{at}: variable ?{var} in the effects of `{operator}` is not bound by its head or precondition")]
    UnboundEffect {
        /// Where the operator is defined.
        at: Span,
        /// The operator.
        operator: String,
        /// The variable, without its `?`.
        var: String,
    },
    /// A file could not be read.
    #[error("cannot read {path}: {source}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        source: std::io::Error,
    },
    /// The knowledge base refused something.
    #[error(transparent)]
    Kb(#[from] candor_kb::KbError),
    /// The plan checker found a plan that its problem does not license.
    #[error("invalid plan: {0}")]
    PlanRejected(String),
    /// The search found no plan; why it stopped says whether a limit did.
    #[error("{0}")]
    NoPlan(crate::limits::StopReason),
    /// The knowledge base names no root task to plan.
    #[error("the knowledge base names no root task: no ({predicate} TASK) fact")]
    NoRootTask {
        /// The predicate that names it (`planningPredicate rootTask`).
        predicate: String,
    },
    /// The knowledge lacks a name the pill binding reads.
    #[error(
        "the knowledge names no (planningPredicate {role} PREDICATE), which the pill binding reads"
    )]
    MissingBinding {
        /// The role.
        role: String,
    },
    /// Arithmetic or a function that cannot be evaluated at planning time.
    #[error("cannot evaluate {expr}: {why}")]
    Eval {
        /// The expression.
        expr: String,
        /// Why.
        why: String,
    },
}

/// The planner's result type.
pub type Result<T> = std::result::Result<T, HtnError>;
