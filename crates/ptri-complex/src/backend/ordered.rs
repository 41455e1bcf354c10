//! The adapter of a persistent ordered map (a B+tree, a red-black tree) to [`VertexMap`], written
//! once: each backend names its map type and the few calls in which the crates differ.

/// Declares a backend over a persistent ordered map of [`super::CountedKey`]s (so that its key
/// comparisons are counted): its unit type, its map type, and the map's constructor, insert,
/// remove (as a `bool`: whether the key was there) and length calls.
macro_rules! ordered_backend {
    (
        $(#[$doc:meta])* $backend:ident, $(#[$mdoc:meta])* $map:ident($inner:ident), name: $name:literal,
        new: $new:expr, insert: $insert:ident, remove: |$m:ident, $key:ident| $remove:expr, len: $len:ident
    ) => {
        $(#[$doc])*
        #[derive(Copy, Clone, Default, Debug)]
        pub struct $backend;

        $(#[$mdoc])*
        #[derive(Clone)]
        pub struct $map<V: Clone + Send + Sync>($inner<super::CountedKey, V>);

        impl super::Backend for $backend {
            const NAME: &'static str = $name;
            const PERSISTENT: bool = true;
            type Map<V: Clone + Send + Sync> = $map<V>;
        }

        impl<V: Clone + Send + Sync> super::VertexMap<V> for $map<V> {
            fn new() -> Self {
                $map($new)
            }
            fn get(&self, k: crate::Vertex) -> Option<&V> {
                crate::counters::dict_op();
                self.0.get(&super::CountedKey(k.id()))
            }
            fn get_mut(&mut self, k: crate::Vertex) -> Option<&mut V> {
                crate::counters::dict_op();
                self.0.get_mut(&super::CountedKey(k.id()))
            }
            fn insert_mut(&mut self, k: crate::Vertex, v: V) {
                crate::counters::dict_op();
                self.0.$insert(super::CountedKey(k.id()), v);
            }
            fn upsert<W>(&mut self, k: crate::Vertex, w: W, modify: impl FnOnce(&mut V, W), insert: impl FnOnce(W) -> V) {
                crate::counters::dict_op();
                let key = super::CountedKey(k.id());
                match self.0.get_mut(&key) {
                    Some(v) => modify(v, w),
                    None => {
                        self.0.$insert(key, insert(w));
                    }
                }
            }
            fn remove_mut(&mut self, k: crate::Vertex) -> bool {
                crate::counters::dict_op();
                let ($m, $key) = (&mut self.0, super::CountedKey(k.id()));
                $remove
            }
            fn len(&self) -> usize {
                self.0.$len()
            }
            fn for_each<'a>(&'a self, f: &mut dyn FnMut(crate::Vertex, &'a V)) {
                for (k, v) in self.0.iter() {
                    f(crate::Vertex::from_id(k.0), v);
                }
            }
            fn ptr_eq(&self, other: &Self) -> bool {
                self.0.ptr_eq(&other.0)
            }
        }
    };
}

pub(super) use ordered_backend;
