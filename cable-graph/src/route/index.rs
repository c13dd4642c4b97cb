//! The observation factors indexed by node: one list per node, in increasing factor index.
//!
//! A node's list starts at [`NodeSlot::first_factor`] and ends at [`NodeSlot::last_factor`];
//! each [`FactorSlot::next`] is the next factor on the same node, a larger index, or
//! [`NO_FACTOR`]. The map only appends factors (a run's block after all the others) and
//! removes them from the end (the current run's block, re-associated as the run grows, or
//! put back when an observation is refused), so
//!
//! * appending factor `f` on node `k` is O(1): `next[last_k] = f`, `last_k = f`;
//! * removing the factors `keep..` from node `k`'s list walks the list to its last factor
//!   below `keep` (its new end), O(factors on `k`);
//! * a node's factors come out in the order they were added, the order in which the map
//!   sums them (so that indexing them changes no result in the last bit).
//!
//! Nothing is allocated: the index is two indices per node and one per factor, in the
//! route storage.

use super::storage::{FactorSlot, NO_FACTOR, NodeSlot};

/// The observation factors on one node, in increasing index, as `(index, factor)`.
pub(crate) struct NodeFactors<'s> {
    sources: &'s [FactorSlot],
    next: usize,
}

impl<'s> Iterator for NodeFactors<'s> {
    type Item = (usize, &'s FactorSlot);

    #[inline(always)]
    fn next(&mut self) -> Option<Self::Item> {
        let index = self.next;
        let factor = self.sources.get(index)?;
        // A list runs in increasing index, so it ends: a link that does not go up ends it.
        self.next = if factor.next > index {
            factor.next
        } else {
            NO_FACTOR
        };
        Some((index, factor))
    }
}

/// The factors among `sources` (the map's factors in use) on the node `slot`.
#[inline(always)]
pub(crate) fn node_factors<'s>(sources: &'s [FactorSlot], slot: &NodeSlot) -> NodeFactors<'s> {
    NodeFactors {
        sources,
        next: slot.first_factor,
    }
}

/// Appends the factors `start..end` of `factors` to their nodes' lists, in that order.
#[inline(always)]
pub(crate) fn link(nodes: &mut [NodeSlot], factors: &mut [FactorSlot], start: usize, end: usize) {
    for f in start..end {
        let Some(slot) = factors.get_mut(f) else {
            break;
        };
        slot.next = NO_FACTOR;
        let Some(node) = nodes.get_mut(slot.node) else {
            continue;
        };
        match factors.get_mut(node.last_factor) {
            Some(last) => last.next = f,
            None => node.first_factor = f,
        }
        node.last_factor = f;
    }
}

/// Removes the factors `keep..end` (the last ones in use) from their nodes' lists.
#[inline(always)]
pub(crate) fn unlink(nodes: &mut [NodeSlot], factors: &mut [FactorSlot], keep: usize, end: usize) {
    for f in keep..end {
        let Some(node) = factors.get(f).and_then(|s| nodes.get_mut(s.node)) else {
            continue;
        };
        if node.last_factor == NO_FACTOR || node.last_factor < keep {
            // Already cut (several of the removed factors on one node), or never there.
            continue;
        }
        let new_last = node_factors(factors, node)
            .map(|(i, _)| i)
            .take_while(|&i| i < keep)
            .last();
        match new_last {
            Some(i) => {
                if let Some(last) = factors.get_mut(i) {
                    last.next = NO_FACTOR;
                }
                node.last_factor = i;
            }
            None => {
                node.first_factor = NO_FACTOR;
                node.last_factor = NO_FACTOR;
            }
        }
    }
}

/// Empties every node's list (the factors are dropped).
#[inline(always)]
pub(crate) fn clear(nodes: &mut [NodeSlot]) {
    for node in nodes {
        node.first_factor = NO_FACTOR;
        node.last_factor = NO_FACTOR;
    }
}
