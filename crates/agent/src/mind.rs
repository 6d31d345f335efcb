//! The robot's mind as every session shares it: the domain knowledge, the
//! words, and the components the session composes (the Hint Engine with its
//! planner and safety guard, the Explanation Synthesizer with the bundled
//! commonsense, the Preference Reasoner's knowledge). Loaded once per
//! process and shared by `Arc`, so that opening a session reads only the
//! person's case and user model.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use candor_assist::HintEngine;
use candor_dialogue::Lexicon;
use candor_explain::Explainer;
use candor_kb::{Context, KnowledgeDir, Pred, Symbol, Term};
use candor_prefs::PrefsKnowledge;
use rustc_hash::FxHashMap;

use crate::error::AgentError;
use crate::speech::Phrases;

/// The manifest roles of the task's knowledge: what planning and explaining
/// reason over. The other roles' files (the words, the need, assistance and
/// safety models, the explanation and preference rules, the case checks)
/// are read by their own components, which keeps planning fast.
const TASK_ROLE: &str = "task";

/// The manifest role of the sentences the agent speaks (with the lexicon,
/// and the Preference Reasoner's names for activities).
const SPEECH_ROLE: &str = "speech";

/// Everything a session needs that is the same for every person.
pub struct Mind {
    pub(crate) knowledge_dir: PathBuf,
    /// The task's knowledge: vocabulary, medication and planning rules.
    pub(crate) domain: Arc<Context>,
    /// The domain with the lexicon and the agent's sentences.
    pub(crate) words: Arc<Context>,
    pub(crate) lexicon: Lexicon,
    pub(crate) phrases: Phrases,
    pub(crate) engine: HintEngine,
    pub(crate) explainer: Explainer,
    pub(crate) prefs: PrefsKnowledge,
    /// What each plan step does to the organizer: `(gridAction STEP EFFECT)`,
    /// read once, as the session judges every placement by it.
    pub(crate) grid_actions: FxHashMap<Symbol, Symbol>,
}

impl std::fmt::Debug for Mind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Mind")
            .field("knowledge_dir", &self.knowledge_dir)
            .finish_non_exhaustive()
    }
}

/// Loads the task's knowledge of the folder `dir`: the files its manifest
/// gives the task role, in the manifest's order.
pub(crate) fn load_domain(dir: &Path) -> Result<Context, AgentError> {
    Ok(KnowledgeDir::open(dir)?.context(&[TASK_ROLE])?)
}

impl Mind {
    /// Loads the mind from the domain folder `knowledge_dir`.
    pub fn load(knowledge_dir: impl AsRef<Path>) -> Result<Arc<Mind>, AgentError> {
        let dir = knowledge_dir.as_ref();
        let folder = KnowledgeDir::open(dir)?;
        let domain = Arc::new(folder.context(&[TASK_ROLE])?);
        let lexicon = Lexicon::from_knowledge(&folder)?;
        let mut words = Context::child(&domain);
        folder.load_into(&mut words, &[SPEECH_ROLE])?;
        let phrases = Phrases::from_kb(&words)?;
        let explainer = Explainer::new(
            Arc::new(candor_commonsense::bundled_index()?),
            lexicon.clone(),
        )?;
        let mut grid_actions = FxHashMap::default();
        let _ = domain.for_each_fact(
            Pred {
                name: Symbol::new("gridAction"),
                arity: 2,
            },
            &[],
            &mut |_, fact| {
                if let [Term::Sym(step), Term::Sym(effect)] = fact.args() {
                    grid_actions.insert(*step, *effect);
                }
                std::ops::ControlFlow::Continue(())
            },
        );
        Ok(Arc::new(Mind {
            grid_actions,
            knowledge_dir: dir.to_path_buf(),
            domain,
            words: Arc::new(words),
            lexicon,
            phrases,
            engine: HintEngine::from_knowledge(&folder)?,
            explainer,
            prefs: PrefsKnowledge::load(&folder)?,
        }))
    }

    /// The domain folder the mind was loaded from.
    pub fn knowledge_dir(&self) -> &Path {
        &self.knowledge_dir
    }

    /// The lexicon sessions speak with.
    pub fn lexicon(&self) -> &Lexicon {
        &self.lexicon
    }

    /// The Hint Engine, with the planner and the safety guard.
    pub fn engine(&self) -> &HintEngine {
        &self.engine
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_mind_can_be_shared_across_threads() {
        fn shared<T: Send + Sync>() {}
        shared::<super::Mind>();
    }
}
