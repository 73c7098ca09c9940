//! The joint cycles found so far in this process, by the one-joint system they belong to.
//!
//! Every fish of a school with one body and one cell starts on the same joint cycle, and a
//! live change of `lag` rebuilds a reference fish whose cycle is the one already found:
//! without this each paid the search (about 1.7 million instructions, most of a
//! `Swimmer::new`). An entry is exactly what the search returns, and the search reads
//! nothing but the key, so a cached cycle is bit for bit the one a new search would find:
//! runs stay deterministic whatever was built before them, on any thread.

use std::sync::Mutex;

use super::JointCycle;
use crate::cpg::Matsuoka;

/// What a joint cycle depends on: the one-joint body and its cell.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Key {
    /// Joint stiffness `K`.
    pub stiffness: f64,
    /// Joint damping `d`.
    pub damping: f64,
    /// The body's length (the one-joint system carries it, though its flow does not read it).
    pub body_length: f64,
    /// The joint's CPG.
    pub cell: Matsuoka,
}

/// How many cycles are kept: a sweep over the cell's or the body's parameters makes one
/// per point, so the oldest go first.
const KEPT: usize = 64;

static CYCLES: Mutex<Vec<(Key, Result<JointCycle, String>)>> = Mutex::new(Vec::new());

/// The cycle of `key`, found by `search` if no fish has found it yet. The search runs
/// outside the lock, so fish built on many threads never wait for each other's search
/// (two may search for the same key at once and keep equal results).
pub(super) fn cycle(
    key: Key,
    search: impl FnOnce() -> Result<JointCycle, String>,
) -> Result<JointCycle, String> {
    // A panic while the lock was held cannot leave a half-written entry (entries are
    // pushed whole), so a poisoned lock's list is still good.
    let found = {
        let list = CYCLES.lock().unwrap_or_else(|e| e.into_inner());
        list.iter().find(|(k, _)| *k == key).map(|(_, c)| c.clone())
    };
    if let Some(found) = found {
        return found;
    }
    let result = search();
    let mut list = CYCLES.lock().unwrap_or_else(|e| e.into_inner());
    if !list.iter().any(|(k, _)| *k == key) {
        if list.len() == KEPT {
            list.drain(..1);
        }
        list.push((key, result.clone()));
    }
    result
}

#[cfg(test)]
mod tests {
    use crate::models::{Fish, ModelKind};

    #[test]
    fn a_cached_cycle_is_the_one_a_new_search_finds() {
        let p = ModelKind::Fish.default_params();
        let first = Fish::from_params(&p)
            .unwrap()
            .joint_cycle()
            .unwrap()
            .clone();
        let again = Fish::from_params(&p).unwrap();
        assert_eq!(again.joint_cycle().unwrap(), &first);
        // A new search, past the cache: bit for bit the cached cycle.
        assert_eq!(again.find_joint_cycle().unwrap(), first);
        // Another body has its own cycle.
        let mut stiff = p.clone();
        stiff.set("stiffness", 60.0).unwrap();
        let other = Fish::from_params(&stiff).unwrap();
        let cycle = other.joint_cycle().unwrap();
        assert_ne!(cycle.period, first.period);
        assert_eq!(&other.find_joint_cycle().unwrap(), cycle);
    }
}
