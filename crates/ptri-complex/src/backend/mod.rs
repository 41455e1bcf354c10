//! The vertex map behind the complex, as a trait, with four backends to compare on the same
//! algorithms.
//!
//! | backend | structure | persistent | `clone` | lookup / update |
//! |---|---|---|---|---|
//! | [`RbTree`] | red-black tree (`rpds::RedBlackTreeMapSync`), as in the paper | yes | O(1) | O(log n) |
//! | [`BTree`] | B+tree (`imbl::OrdMap`) | yes | O(1) | O(log n) |
//! | [`Trie`] | 16-way radix trie over dense vertex ids (this crate) | yes | O(1) | O(log₁₆ id) |
//! | [`Ephemeral`] | a plain `Vec` indexed by id | **no** | O(n) | O(1) |
//!
//! Every backend has value semantics, so every backend passes the same test suite; what differs is
//! the cost. [`Ephemeral`] exists only to measure what persistence costs: cloning it copies the
//! whole table, so keeping old versions with it is O(n) per version.
//!
//! Counting (see [`counters`](crate::counters)): each map call is one dictionary operation; key
//! comparisons are the `Ord` calls a search tree makes (one per red-black node, a binary search's
//! worth per B-tree node), one per trie node visited, and one per `Vec` access for the ephemeral map.

mod btree;
mod ephemeral;
mod ordered;
mod rbtree;
mod trie;

pub use btree::BTree;
pub use ephemeral::Ephemeral;
pub use rbtree::RbTree;
pub use trie::Trie;

use crate::Vertex;
use std::fmt::Debug;

/// A map from [`Vertex`] to `V` with value semantics: `clone` gives an independent map (O(1) for the
/// persistent backends, which then share structure until one of them changes).
pub trait VertexMap<V>: Clone + Send + Sync {
    /// The empty map.
    fn new() -> Self;
    /// The value at `k`.
    fn get(&self, k: Vertex) -> Option<&V>;
    /// The value at `k`, to change in place; path-copies whatever is shared with other versions.
    fn get_mut(&mut self, k: Vertex) -> Option<&mut V>;
    /// Sets `k` to `v`, replacing any value there.
    fn insert_mut(&mut self, k: Vertex, v: V);
    /// Changes the value at `k` with `modify`, or sets it to `insert(w)` if there is none. One
    /// dictionary operation (its key comparisons count every descent it makes).
    fn upsert<W>(&mut self, k: Vertex, w: W, modify: impl FnOnce(&mut V, W), insert: impl FnOnce(W) -> V);
    /// Removes `k`; whether it was there.
    fn remove_mut(&mut self, k: Vertex) -> bool;
    /// The number of keys.
    fn len(&self) -> usize;
    /// Whether there are no keys.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }
    /// Calls `f` on every entry in ascending key order.
    fn for_each<'a>(&'a self, f: &mut dyn FnMut(Vertex, &'a V));
    /// Whether the two maps share their root (and so are equal). Always `false` for an ephemeral map
    /// unless it is the same object.
    fn ptr_eq(&self, other: &Self) -> bool;
}

/// A family of vertex maps: the type parameter of [`Complex`](crate::Complex).
pub trait Backend: Copy + Clone + Default + Debug + Send + Sync + 'static {
    /// The name used on command lines and in benchmark tables.
    const NAME: &'static str;
    /// Whether `clone` is O(1) with structure sharing.
    const PERSISTENT: bool;
    /// The map type for values `V`.
    type Map<V: Clone + Send + Sync>: VertexMap<V>;
}

/// The names of all backends, in the order benchmarks print them.
pub const NAMES: [&str; 4] = [RbTree::NAME, BTree::NAME, Trie::NAME, Ephemeral::NAME];

/// A key that counts its comparisons, for the search-tree backends.
#[derive(Copy, Clone, PartialEq, Eq, Hash)]
pub(crate) struct CountedKey(pub(crate) u32);

impl Ord for CountedKey {
    #[inline]
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        crate::counters::compares(1);
        self.0.cmp(&other.0)
    }
}

impl PartialOrd for CountedKey {
    #[inline]
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}
