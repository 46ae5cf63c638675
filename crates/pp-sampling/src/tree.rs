//! Trees shared by the planners: vertex storage, path extraction and cost propagation.

/// Sentinel parent of a root vertex.
pub(crate) const NO_PARENT: u32 = u32::MAX;

/// The states from the root to `node`, following `parent` links.
pub(crate) fn trace_to_root<const D: usize>(pos: &[[f64; D]], parent: &[u32], node: u32) -> Vec<[f64; D]> {
    let mut out = Vec::new();
    let mut v = node;
    while v != NO_PARENT {
        out.push(pos[v as usize]);
        v = parent[v as usize];
    }
    out.reverse();
    out
}

/// Every (parent, child) edge of a tree, for drawing.
pub(crate) fn tree_edges<const D: usize>(pos: &[[f64; D]], parent: &[u32]) -> Vec<([f64; D], [f64; D])> {
    parent.iter().enumerate().filter(|(_, p)| **p != NO_PARENT).map(|(c, p)| (pos[*p as usize], pos[c])).collect()
}

/// A tree whose vertices carry cost-to-come and child lists, so a rewired vertex can pass its
/// new cost down to its descendants (RRT*, Informed RRT*, BIT*).
pub(crate) struct CostTree<const D: usize> {
    pub(crate) pos: Vec<[f64; D]>,
    pub(crate) parent: Vec<u32>,
    pub(crate) cost: Vec<f64>,
    pub(crate) children: Vec<Vec<u32>>,
    stack: Vec<u32>,
}

impl<const D: usize> CostTree<D> {
    pub(crate) fn new() -> Self {
        Self { pos: Vec::new(), parent: Vec::new(), cost: Vec::new(), children: Vec::new(), stack: Vec::new() }
    }

    pub(crate) fn len(&self) -> usize {
        self.pos.len()
    }

    /// Adds a vertex (a root when `parent == NO_PARENT`) and returns its id.
    pub(crate) fn push(&mut self, p: [f64; D], parent: u32, cost: f64) -> u32 {
        let id = self.pos.len() as u32;
        self.pos.push(p);
        self.parent.push(parent);
        self.cost.push(cost);
        self.children.push(Vec::new());
        if parent != NO_PARENT {
            self.children[parent as usize].push(id);
        }
        id
    }

    /// Makes `new_parent` the parent of `node`, whose cost becomes `new_cost`, and shifts the
    /// cost of every descendant by the same amount.
    pub(crate) fn reparent(&mut self, node: u32, new_parent: u32, new_cost: f64) {
        let old = self.parent[node as usize];
        if old != NO_PARENT {
            let siblings = &mut self.children[old as usize];
            if let Some(k) = siblings.iter().position(|&c| c == node) {
                siblings.swap_remove(k);
            }
        }
        self.parent[node as usize] = new_parent;
        self.children[new_parent as usize].push(node);
        let delta = new_cost - self.cost[node as usize];
        self.cost[node as usize] = new_cost;
        self.stack.clear();
        self.stack.extend_from_slice(&self.children[node as usize]);
        while let Some(c) = self.stack.pop() {
            self.cost[c as usize] += delta;
            self.stack.extend_from_slice(&self.children[c as usize]);
        }
    }

    /// Detaches `node` from its parent (it becomes a root with cost `cost`); its descendants
    /// keep their links and costs.
    pub(crate) fn detach(&mut self, node: u32, cost: f64) {
        let old = self.parent[node as usize];
        if old != NO_PARENT {
            let siblings = &mut self.children[old as usize];
            if let Some(k) = siblings.iter().position(|&c| c == node) {
                siblings.swap_remove(k);
            }
        }
        self.parent[node as usize] = NO_PARENT;
        self.cost[node as usize] = cost;
    }

    /// The vertices of the subtree rooted at `node` (itself included), in depth-first order.
    pub(crate) fn subtree(&self, node: u32, out: &mut Vec<u32>) {
        out.clear();
        out.push(node);
        let mut k = 0;
        while k < out.len() {
            let v = out[k];
            out.extend_from_slice(&self.children[v as usize]);
            k += 1;
        }
    }

    /// Frees every vertex `v` with `!keep[v]` and renumbers the others in order. A kept vertex
    /// whose parent is freed becomes a root (its cost is left for the caller to set). Returns
    /// the map from old ids to new ones (`NO_PARENT` for a freed vertex).
    pub(crate) fn retain(&mut self, keep: &[bool]) -> Vec<u32> {
        let mut map = vec![NO_PARENT; self.len()];
        let mut n = 0u32;
        for (v, m) in map.iter_mut().enumerate() {
            if keep[v] {
                *m = n;
                n += 1;
            }
        }
        let mut w = 0;
        for (v, &kept) in keep.iter().enumerate().take(self.len()) {
            if kept {
                self.pos[w] = self.pos[v];
                self.cost[w] = self.cost[v];
                let p = self.parent[v];
                self.parent[w] = if p == NO_PARENT { NO_PARENT } else { map[p as usize] };
                w += 1;
            }
        }
        self.pos.truncate(w);
        self.cost.truncate(w);
        self.parent.truncate(w);
        self.children.truncate(w);
        for c in &mut self.children {
            c.clear();
        }
        for v in 0..w {
            let p = self.parent[v];
            if p != NO_PARENT {
                self.children[p as usize].push(v as u32);
            }
        }
        self.pos.shrink_to_fit();
        self.cost.shrink_to_fit();
        self.parent.shrink_to_fit();
        self.children.shrink_to_fit();
        map
    }

    pub(crate) fn path_to(&self, node: u32) -> Vec<[f64; D]> {
        trace_to_root(&self.pos, &self.parent, node)
    }

    pub(crate) fn edges(&self) -> Vec<([f64; D], [f64; D])> {
        tree_edges(&self.pos, &self.parent)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reparent_moves_descendant_costs() {
        let mut t = CostTree::<1>::new();
        let r = t.push([0.0], NO_PARENT, 0.0);
        let a = t.push([5.0], r, 5.0);
        let b = t.push([6.0], a, 6.0);
        let c = t.push([7.0], b, 7.0);
        let d = t.push([1.0], r, 1.0);
        t.reparent(a, d, 4.0);
        assert_eq!(t.cost, vec![0.0, 4.0, 5.0, 6.0, 1.0]);
        assert_eq!(t.path_to(c), vec![[0.0], [1.0], [5.0], [6.0], [7.0]]);
        assert!(t.children[r as usize] == vec![d]);
        assert_eq!(t.edges().len(), 4);
        // Free `a` (1): `b` becomes a root, `c` stays its child; ids are renumbered.
        let map = t.retain(&[true, false, true, true, true]);
        assert_eq!(map, vec![0, NO_PARENT, 1, 2, 3]);
        assert_eq!(t.parent, vec![NO_PARENT, NO_PARENT, 1, 0]);
        assert_eq!(t.children, vec![vec![3], vec![2], vec![], vec![]]);
        let mut sub = Vec::new();
        t.subtree(1, &mut sub);
        assert_eq!(sub, vec![1, 2]);
        t.detach(3, 9.0);
        assert_eq!((t.parent[3], t.cost[3], t.children[0].len()), (NO_PARENT, 9.0, 0));
    }
}
