//! Hsu's unravelling of a simple cell mapping: the cell map is a functional graph (each
//! cell has one image), so following images from any cell ends in a cycle of cells, a
//! *periodic group*. One pass over the cells labels every cell with its group, whether it
//! is periodic, and the steps it takes to reach the group; linear in the cells.
//!
//! ```text
//!   for each cell not yet labelled: follow images, marking the path, until
//!     a cell marked on this path   -> its part of the path from there is a new periodic
//!                                     group (period = its length); the rest is transient
//!     a cell already labelled      -> the whole path joins that cell's group
//!   steps(path cell) = steps(where the path ended) + distance along the path
//! ```
//! (C. S. Hsu, *A theory of cell-to-cell mapping dynamical systems*, J. Appl. Mech. 47
//! (1980) 931-939; *Cell-to-Cell Mapping*, Springer 1987, ch. 5.)

/// The labels of an unravelled cell map.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Unravelled {
    /// Group of each cell (cells and sinks alike).
    pub group: Vec<u32>,
    /// Steps from each cell to its group's periodic cells (0 on them).
    pub steps: Vec<u32>,
    /// Whether each cell is periodic.
    pub periodic: Vec<bool>,
    /// The periodic cells of each group, in image order.
    pub groups: Vec<Vec<u32>>,
}

const UNSEEN: u32 = u32::MAX;
const ON_PATH: u32 = u32::MAX - 1;

/// Unravel the functional graph `image` (every entry an index into `image`).
pub(crate) fn unravel(image: &[u32]) -> Unravelled {
    let total = image.len();
    let mut group = vec![UNSEEN; total];
    let mut steps = vec![0u32; total];
    let mut periodic = vec![false; total];
    let mut position = vec![0u32; total];
    let mut groups: Vec<Vec<u32>> = Vec::new();
    let mut path: Vec<u32> = Vec::new();
    for start in 0..total {
        if group[start] != UNSEEN {
            continue;
        }
        path.clear();
        let mut z = start;
        while group[z] == UNSEEN {
            group[z] = ON_PATH;
            position[z] = path.len() as u32;
            path.push(z as u32);
            z = image[z] as usize;
        }
        let (g, base, tail_len) = if group[z] == ON_PATH {
            // A new periodic group: the path from z's position on.
            let from = position[z] as usize;
            let g = groups.len() as u32;
            let cycle = path[from..].to_vec();
            for &c in &cycle {
                group[c as usize] = g;
                periodic[c as usize] = true;
            }
            groups.push(cycle);
            (g, 0, from)
        } else {
            (group[z], steps[z], path.len())
        };
        for (k, &c) in path[..tail_len].iter().rev().enumerate() {
            group[c as usize] = g;
            steps[c as usize] = base + k as u32 + 1;
        }
    }
    Unravelled {
        group,
        steps,
        periodic,
        groups,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cycle_its_tail_and_a_fixed_cell() {
        // 0 -> 1 -> 2 -> 3 -> 1 (period 3, 0 one step away); 4 -> 4; 5 -> 0 (two steps).
        let u = unravel(&[1, 2, 3, 1, 4, 0]);
        assert_eq!(u.groups.len(), 2);
        assert_eq!(u.groups[0], vec![1, 2, 3]);
        assert_eq!(u.groups[1], vec![4]);
        assert_eq!(u.group, vec![0, 0, 0, 0, 1, 0]);
        assert_eq!(u.steps, vec![1, 0, 0, 0, 0, 2]);
        assert_eq!(u.periodic, vec![false, true, true, true, true, false]);
    }

    #[test]
    fn a_long_chain_is_linear_and_counts_steps() {
        let n = 100_000u32;
        let image: Vec<u32> = (0..n).map(|i| i.saturating_sub(1)).collect();
        let u = unravel(&image);
        assert_eq!(u.groups, vec![vec![0]]);
        assert_eq!(u.steps[n as usize - 1], n - 1);
    }
}
