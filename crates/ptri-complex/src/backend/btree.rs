use imbl::OrdMap;

super::ordered::ordered_backend!(
    /// A persistent B+tree (`imbl::OrdMap`): wide nodes, fewer cache misses than a binary tree.
    BTree,
    /// The [`BTree`] map.
    BTreeMap(OrdMap),
    name: "btree",
    new: OrdMap::new(),
    insert: insert,
    remove: |m, k| m.remove(&k).is_some(),
    len: len
);
