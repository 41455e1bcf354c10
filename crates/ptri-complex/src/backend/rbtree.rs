use rpds::RedBlackTreeMapSync;

super::ordered::ordered_backend!(
    /// The paper's backend: a persistent red-black tree (`rpds::RedBlackTreeMapSync`, `Arc` nodes).
    RbTree,
    /// The [`RbTree`] map.
    RbTreeMap(RedBlackTreeMapSync),
    name: "rbtree",
    new: RedBlackTreeMapSync::new_sync(),
    insert: insert_mut,
    remove: |m, k| m.remove_mut(&k),
    len: size
);
