//! A map with a bound on its entries, for the service's caches: a server that runs for
//! weeks over thousands of learners must not keep every network it ever loaded. When full,
//! the entry inserted first goes (what was used long ago is what a trainer most likely left);
//! the caches hold only what can be read again from storage, so an eviction costs a read.

use std::collections::{HashMap, VecDeque};
use std::hash::Hash;
use std::sync::Mutex;

/// A bounded map behind a lock.
#[derive(Debug)]
pub(crate) struct BoundedCache<K, V> {
    inner: Mutex<Entries<K, V>>,
    capacity: usize,
}

#[derive(Debug)]
struct Entries<K, V> {
    map: HashMap<K, V>,
    order: VecDeque<K>,
}

impl<K: Eq + Hash + Clone, V: Clone> BoundedCache<K, V> {
    /// An empty cache of at most `capacity` entries (at least one).
    pub(crate) fn new(capacity: usize) -> Self {
        Self { inner: Mutex::new(Entries { map: HashMap::new(), order: VecDeque::new() }), capacity: capacity.max(1) }
    }

    /// The value of `key`, if cached.
    pub(crate) fn get(&self, key: &K) -> Option<V> {
        self.inner.lock().ok().and_then(|e| e.map.get(key).cloned())
    }

    /// Caches `value` under `key` unless `keep_old` says the cached one should stay.
    pub(crate) fn insert_unless(&self, key: K, value: V, keep_old: impl FnOnce(&V) -> bool) {
        let Ok(mut e) = self.inner.lock() else { return };
        match e.map.get_mut(&key) {
            Some(old) if keep_old(old) => {}
            Some(old) => *old = value,
            None => {
                while e.map.len() >= self.capacity {
                    let Some(oldest) = e.order.pop_front() else { break };
                    e.map.remove(&oldest);
                }
                e.order.push_back(key.clone());
                e.map.insert(key, value);
            }
        }
    }

    /// Caches `value` under `key`.
    pub(crate) fn insert(&self, key: K, value: V) {
        self.insert_unless(key, value, |_| false);
    }
}

#[cfg(test)]
mod tests {
    use super::BoundedCache;

    #[test]
    fn the_oldest_entry_goes_when_the_cache_is_full() {
        let cache = BoundedCache::new(2);
        cache.insert(1, "a");
        cache.insert(2, "b");
        cache.insert(1, "a2");
        cache.insert(3, "c");
        assert_eq!((cache.get(&1), cache.get(&2), cache.get(&3)), (None, Some("b"), Some("c")));
    }

    #[test]
    fn a_value_kept_by_the_caller_is_not_replaced() {
        let cache = BoundedCache::new(4);
        cache.insert("learner", 5);
        cache.insert_unless("learner", 3, |old| *old > 3);
        assert_eq!(cache.get(&"learner"), Some(5));
        cache.insert_unless("learner", 7, |old| *old > 7);
        assert_eq!(cache.get(&"learner"), Some(7));
    }
}
