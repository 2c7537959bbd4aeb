//! The last answers of `/api/eig`, kept by request.

use axum::body::Bytes;
use std::sync::Arc;

/// The last answers of `/api/eig`, by request: page loads and many viewers of one bicycle
/// ask the same again. A request that arrives while its answer is being computed waits for
/// that computation instead of queueing for one of its own. Bounded, oldest first out.
#[derive(Default)]
pub struct AnswerCache {
    entries: std::sync::Mutex<std::collections::VecDeque<(String, Answer)>>,
}

/// One request's answer, computed once.
type Answer = Arc<tokio::sync::OnceCell<Bytes>>;

impl AnswerCache {
    /// How many answers are kept (each about 180 kB at 1,001 speeds).
    const CAPACITY: usize = 64;

    /// The cell of `key`'s answer, new and empty if it has none.
    pub(super) fn cell(&self, key: &str) -> Answer {
        let mut entries = self
            .entries
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        if let Some((_, cell)) = entries.iter().find(|(k, _)| k == key) {
            return cell.clone();
        }
        if entries.len() == Self::CAPACITY {
            entries.pop_front();
        }
        let cell = Answer::default();
        entries.push_back((key.to_string(), cell.clone()));
        cell
    }

    /// Let go of `key`'s answer (those waiting for it still get it).
    pub(super) fn forget(&self, key: &str) {
        let mut entries = self
            .entries
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner);
        entries.retain(|(k, _)| k != key);
    }

    /// Whether a request of `key` and its answer of `answer` bytes are kept: those of the
    /// page's size are (about 180 kB at 1,001 speeds); a large upload or grid is not, so the
    /// cache holds at most `CAPACITY` MiB.
    pub(super) fn keeps(key: &str, answer: usize) -> bool {
        key.len() <= 64 * 1024 && answer <= 1024 * 1024 - 64 * 1024
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A request's answer is kept under its own key, the same cell for the same request,
    /// and the oldest is let go when the cache is full.
    #[test]
    fn the_answer_cache_keeps_the_latest_requests() {
        let cache = AnswerCache::default();
        let first = cache.cell("a");
        first.set(Bytes::from_static(b"1")).unwrap();
        assert_eq!(cache.cell("a").get(), Some(&Bytes::from_static(b"1")));
        assert_eq!(cache.cell("b").get(), None);
        for k in 0..AnswerCache::CAPACITY {
            cache.cell(&k.to_string());
        }
        assert_eq!(cache.cell("a").get(), None);
        cache.forget("0");
        assert!(cache.entries.lock().unwrap().iter().all(|(k, _)| k != "0"));
        assert!(AnswerCache::keeps("{}", 180_000));
        assert!(!AnswerCache::keeps("{}", 17_600_000));
        assert!(!AnswerCache::keeps(&"x".repeat(100_000), 180_000));
    }
}
