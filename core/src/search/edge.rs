//! The edge hold-out: the training demonstrations whose task parameters are vertices of the
//! convex hull of the training γ set. Candidates fit the others (the inner demonstrations) and
//! are scored on these — the only extrapolation evidence a user's own data hold: the hull's
//! vertices are the points no mixture of the other demonstrations reaches.
//!
//! On a line the vertices are the two outermost γ; on a grid, its corners. Each axis is first
//! scaled to the training box, so the test does not depend on units. A point is a vertex when
//! it is not a convex combination of the other distinct points, decided by non-negative least
//! squares (Lawson & Hanson) with the sum-to-one condition as a heavily weighted extra row.
//! Repeated demonstrations at one γ count as one point and are held out together.

use nalgebra::{DMatrix, DVector};

use crate::data::{Split, Task};

/// Weight of the sum-to-one row: far larger than any distance in the unit box.
const SUM_WEIGHT: f64 = 1e3;
/// Residual above which a point lies outside the hull of the others (unit-box scale).
const OUTSIDE: f64 = 1e-7;

/// Which training demonstrations are fitted and which are held out as the edge.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct EdgeSplit {
    /// Indices (into `task.demos`) of the inner training demonstrations.
    pub inner: Vec<usize>,
    /// Indices of the edge demonstrations (hull vertices).
    pub edge: Vec<usize>,
}

/// `min ‖A x − b‖` subject to `x ≥ 0` (Lawson & Hanson's active-set method).
fn nnls(a: &DMatrix<f64>, b: &DVector<f64>) -> DVector<f64> {
    let n = a.ncols();
    let mut x = DVector::<f64>::zeros(n);
    let mut passive = vec![false; n];
    let tol = 1e-12 * a.norm().max(1.0);
    for _ in 0..3 * n + 3 {
        let w = a.transpose() * (b - a * &x);
        let Some(j) = (0..n)
            .filter(|&j| !passive[j] && w[j] > tol)
            .max_by(|&p, &q| w[p].total_cmp(&w[q]))
        else {
            break;
        };
        passive[j] = true;
        for _ in 0..3 * n + 3 {
            let cols: Vec<usize> = (0..n).filter(|&i| passive[i]).collect();
            let sub = DMatrix::from_fn(a.nrows(), cols.len(), |r, c| a[(r, cols[c])]);
            let Ok(s) = sub.svd(true, true).solve(b, 1e-14) else {
                return x;
            };
            if s.iter().all(|&v| v > 0.0) {
                x.fill(0.0);
                for (c, &i) in cols.iter().enumerate() {
                    x[i] = s[c];
                }
                break;
            }
            // Step from x towards s until the first passive coefficient reaches zero.
            let mut alpha = 1.0f64;
            for (c, &i) in cols.iter().enumerate() {
                if s[c] <= 0.0 {
                    alpha = alpha.min(x[i] / (x[i] - s[c]));
                }
            }
            for (c, &i) in cols.iter().enumerate() {
                x[i] += alpha * (s[c] - x[i]);
                if x[i] <= tol {
                    x[i] = 0.0;
                    passive[i] = false;
                }
            }
        }
    }
    x
}

/// Indices of the points that are vertices of the convex hull of `points` (all of the same
/// dimension, already scaled; no duplicates).
pub fn hull_vertices(points: &[Vec<f64>]) -> Vec<usize> {
    let m = points.len();
    let dim = points.first().map_or(0, Vec::len);
    if m <= 1 || dim == 0 {
        return (0..m).collect();
    }
    (0..m)
        .filter(|&p| {
            let others: Vec<usize> = (0..m).filter(|&q| q != p).collect();
            let a = DMatrix::from_fn(dim + 1, others.len(), |r, c| {
                if r < dim {
                    points[others[c]][r]
                } else {
                    SUM_WEIGHT
                }
            });
            let b = DVector::from_fn(
                dim + 1,
                |r, _| {
                    if r < dim {
                        points[p][r]
                    } else {
                        SUM_WEIGHT
                    }
                },
            );
            let x = nnls(&a, &b);
            (&a * x - b).norm() > OUTSIDE
        })
        .collect()
}

/// The training demonstrations grouped by distinct γ, and which groups are hull vertices.
struct Hull {
    /// Training demonstration indices, grouped by distinct γ (in order of first appearance).
    groups: Vec<Vec<usize>>,
    /// Indices into `groups` of the hull's vertices.
    vertices: Vec<usize>,
}

impl Hull {
    /// Whether holding out every vertex leaves the `n + 1` distinct γ that span `n`
    /// parameters.
    fn has_edge(&self, n: usize) -> bool {
        self.groups.len() - self.vertices.len() > n
    }

    fn of(task: &Task) -> Hull {
        let boxes = &task.domain.training_box;
        let scaled = |g: &[f64]| -> Vec<f64> {
            g.iter()
                .zip(boxes)
                .map(|(v, [lo, hi])| if hi > lo { (v - lo) / (hi - lo) } else { 0.0 })
                .collect()
        };
        let mut distinct: Vec<&[f64]> = Vec::new();
        let mut groups: Vec<Vec<usize>> = Vec::new();
        for (i, demo) in task.demos_in(Split::Training) {
            let g = demo.gamma.as_slice();
            match distinct
                .iter()
                .position(|d| d.iter().zip(g).all(|(a, b)| a == b))
            {
                Some(k) => groups[k].push(i),
                None => {
                    distinct.push(g);
                    groups.push(vec![i]);
                }
            }
        }
        let points: Vec<Vec<f64>> = distinct.iter().map(|g| scaled(g)).collect();
        Hull {
            vertices: hull_vertices(&points),
            groups,
        }
    }
}

/// The edge split of a task's training demonstrations, or `None` when holding out the hull
/// vertices would leave fewer distinct γ than it takes to span the parameters (`n + 1`), or
/// the task has no parameters: then selection falls back to [`vertex_folds`] or, without
/// those, to held-out time steps alone.
pub fn edge_split(task: &Task) -> Option<EdgeSplit> {
    let n = task.params.len();
    if n == 0 {
        return None;
    }
    let hull = Hull::of(task);
    if !hull.has_edge(n) {
        return None;
    }
    let mut split = EdgeSplit {
        inner: Vec::new(),
        edge: Vec::new(),
    };
    for (k, group) in hull.groups.iter().enumerate() {
        let side = if hull.vertices.contains(&k) {
            &mut split.edge
        } else {
            &mut split.inner
        };
        side.extend(group);
    }
    split.inner.sort_unstable();
    split.edge.sort_unstable();
    Some(split)
}

/// Most vertices [`vertex_folds`] holds out: each one costs a refit of every ranked candidate.
pub const MAX_VERTEX_FOLDS: usize = 8;

/// Where the edge cannot be held out all at once (too few inner γ: a 2 × 2 × 2 cube is all
/// corners), the hull vertices held out one at a time: each fold is one vertex's
/// demonstrations, and the rest must still span the parameters (`n + 1` distinct γ). Empty
/// where there is an edge split, no parameter, or too few distinct γ. At most
/// [`MAX_VERTEX_FOLDS`], spread evenly over the vertices.
pub fn vertex_folds(task: &Task) -> Vec<Vec<usize>> {
    let n = task.params.len();
    if n == 0 {
        return Vec::new();
    }
    let hull = Hull::of(task);
    if hull.has_edge(n) || hull.groups.len() < n + 2 {
        return Vec::new();
    }
    let v = hull.vertices.len();
    let folds = v.min(MAX_VERTEX_FOLDS);
    (0..folds)
        .map(|f| hull.groups[hull.vertices[f * v / folds]].clone())
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::data::BuiltinTask;

    fn gammas(task: &Task, idx: &[usize]) -> Vec<Vec<f64>> {
        idx.iter().map(|&i| task.demos[i].gamma.clone()).collect()
    }

    #[test]
    fn a_line_holds_out_its_two_ends() {
        let toy = BuiltinTask::Toy.task();
        let s = edge_split(&toy).expect("ten gammas");
        let [lo, hi] = toy.domain.training_box[0];
        assert_eq!(gammas(&toy, &s.edge), vec![vec![lo], vec![hi]]);
        assert_eq!(s.inner.len(), 8);
        let phi4 = BuiltinTask::Phi4.task();
        let s = edge_split(&phi4).expect("five gammas");
        assert_eq!((s.inner.len(), s.edge.len()), (3, 2));
    }

    #[test]
    fn a_grid_holds_out_its_corners() {
        let phi2 = BuiltinTask::Phi2.task();
        let s = edge_split(&phi2).expect("4 x 4 grid");
        assert_eq!(s.edge.len(), 4);
        let b = &phi2.domain.training_box;
        for g in gammas(&phi2, &s.edge) {
            for (v, [lo, hi]) in g.iter().zip(b) {
                assert!(v == lo || v == hi, "{g:?} is a corner");
            }
        }
        let phi3 = BuiltinTask::Phi3.task();
        let s = edge_split(&phi3).expect("3 x 3 x 3 grid");
        assert_eq!((s.inner.len(), s.edge.len()), (19, 8));
    }

    #[test]
    fn scattered_points_and_repeats() {
        // A triangle with a point inside and one on an edge; the inside point twice.
        let pts = vec![
            vec![0.0, 0.0],
            vec![1.0, 0.0],
            vec![0.0, 1.0],
            vec![0.25, 0.25],
            vec![0.5, 0.5],
        ];
        assert_eq!(hull_vertices(&pts), vec![0, 1, 2]);
        let mut task = BuiltinTask::Phi2.task();
        let copy = task.demos[7].clone();
        task.demos.push(copy);
        task.splits.push(task.splits[7]);
        let s = edge_split(&task).expect("grid");
        assert_eq!(s.edge.len() + s.inner.len(), 17);
        // The repeat of a corner is held out with it.
        let corner_again = task.demos.len() - 1;
        assert_eq!(
            s.edge.contains(&corner_again),
            s.edge.contains(&7),
            "both copies on the same side"
        );
    }

    /// `task` with only the training demonstrations `keep` still in training.
    fn only(mut task: Task, keep: &[usize]) -> Task {
        for (i, s) in task.splits.iter_mut().enumerate() {
            if !keep.contains(&i) && *s == Split::Training {
                *s = Split::Extrapolation;
            }
        }
        task
    }

    /// Φ3's training demonstrations at the corners of its training cube.
    pub(crate) fn phi3_corners() -> Task {
        let task = BuiltinTask::Phi3.task();
        let b = task.domain.training_box.clone();
        let corners: Vec<usize> = task
            .demos_in(Split::Training)
            .filter(|(_, d)| {
                d.gamma
                    .iter()
                    .zip(&b)
                    .all(|(v, [lo, hi])| v == lo || v == hi)
            })
            .map(|(i, _)| i)
            .collect();
        only(task, &corners)
    }

    #[test]
    fn a_cube_of_corners_is_held_out_one_vertex_at_a_time() {
        let cube = phi3_corners();
        assert_eq!(cube.demos_in(Split::Training).count(), 8);
        assert_eq!(edge_split(&cube), None, "every γ is a vertex");
        let folds = vertex_folds(&cube);
        assert_eq!(folds.len(), 8);
        let mut held: Vec<usize> = folds.iter().flatten().copied().collect();
        held.sort_unstable();
        let all: Vec<usize> = cube.demos_in(Split::Training).map(|(i, _)| i).collect();
        assert_eq!(held, all, "each corner once");
        // Where there is an edge, no folds.
        for t in [BuiltinTask::Toy, BuiltinTask::Phi2, BuiltinTask::Phi3] {
            assert!(vertex_folds(&t.task()).is_empty());
        }
        // Three γ on a line: the two ends in turn; two γ: the rest cannot span, no folds.
        let toy = BuiltinTask::Toy.task();
        let first: Vec<usize> = toy.demos_in(Split::Training).map(|(i, _)| i).collect();
        let three = only(toy.clone(), &first[..3]);
        assert_eq!(vertex_folds(&three), vec![vec![first[0]], vec![first[2]]]);
        assert!(vertex_folds(&only(toy, &first[..2])).is_empty());
    }

    #[test]
    fn too_few_demonstrations_fall_back() {
        let mut toy = BuiltinTask::Toy.task();
        // Keep three training demonstrations: the two ends leave one inner γ, below n + 1 = 2.
        let keep: Vec<usize> = toy
            .demos_in(Split::Training)
            .map(|(i, _)| i)
            .take(3)
            .collect();
        for (i, s) in toy.splits.iter_mut().enumerate() {
            if !keep.contains(&i) {
                *s = Split::Extrapolation;
            }
        }
        assert_eq!(edge_split(&toy), None);
    }
}
