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
    }
}
