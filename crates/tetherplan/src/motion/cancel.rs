//! Stopping a plan from another thread.

use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// A flag that stops planning: every [`plan`] whose [`PlannerSettings::cancel`] is (a clone
/// of) this token stops soon after [`CancelToken::cancel`] and returns
/// [`Error::Cancelled`](crate::Error::Cancelled). Clones share the flag; a token is never
/// reset, so use a new one for the next plan.
///
/// ```
/// use tetherplan::motion::CancelToken;
/// let token = CancelToken::new();
/// let other_thread = token.clone();
/// assert!(!token.is_cancelled());
/// other_thread.cancel();
/// assert!(token.is_cancelled());
/// ```
///
/// [`plan`]: crate::motion::ompl::plan
/// [`PlannerSettings::cancel`]: crate::motion::planner::PlannerSettings::cancel
#[derive(Debug, Clone, Default)]
pub struct CancelToken(Arc<AtomicBool>);

impl CancelToken {
    /// A token that is not cancelled.
    pub fn new() -> Self {
        Self::default()
    }

    /// Cancels every plan that uses this token (or a clone of it), now and later.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Release);
    }

    /// `true` once [`CancelToken::cancel`] was called on this token or a clone.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Acquire)
    }
}

/// Two tokens are equal when they are clones of each other (they share the flag).
impl PartialEq for CancelToken {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}
