//! The Pareto front of complexity against validation error, and the rule that picks one
//! point of it.
//!
//! Errors below a round-off floor count as the floor: on noise-free data the law fits to
//! round-off, and a more complex candidate that reaches a smaller round-off is not better.
//!
//! The pick (docs/training.md, "Which equation is picked"): among the front's points whose
//! error is within `window` (1.5) of the lowest, the one with the largest drop of log error
//! per unit of complexity from its predecessor on the front — the symbolic-regression
//! convention (PySR's "best"). When the simplest point of the whole front is itself within the
//! window, it has no predecessor to be measured against and is picked: nothing simpler fits
//! about as well.

/// One candidate as the front sees it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// Non-zero parameters.
    pub complexity: usize,
    /// Validation error (MSE).
    pub error: f64,
}

/// Indices of the non-dominated points, simplest first: no other point is at most as complex
/// and strictly more accurate, or strictly less complex and at most as inaccurate. Among equal
/// points the first index stays.
pub fn front(points: &[Point], floor: f64) -> Vec<usize> {
    let eff = |p: &Point| p.error.max(floor);
    let mut order: Vec<usize> = (0..points.len())
        .filter(|&i| points[i].error.is_finite())
        .collect();
    order.sort_by(|&a, &b| {
        points[a]
            .complexity
            .cmp(&points[b].complexity)
            .then(eff(&points[a]).total_cmp(&eff(&points[b])))
            .then(a.cmp(&b))
    });
    let mut out: Vec<usize> = Vec::new();
    let mut best = f64::INFINITY;
    for i in order {
        if eff(&points[i]) < best {
            best = eff(&points[i]);
            out.push(i);
        }
    }
    out
}

/// The index (into `points`) the rule picks from `front` (as returned by [`front`]).
pub fn pick(points: &[Point], front: &[usize], floor: f64, window: f64) -> Option<usize> {
    let eff = |i: usize| points[i].error.max(floor);
    let lowest = front.iter().map(|&i| eff(i)).fold(f64::INFINITY, f64::min);
    let within = |i: usize| eff(i) <= window * lowest;
    let first = *front.first()?;
    if within(first) {
        return Some(first);
    }
    let mut best: Option<(f64, usize)> = None;
    for w in front.windows(2) {
        let (prev, cur) = (w[0], w[1]);
        if !within(cur) {
            continue;
        }
        let dc = (points[cur].complexity - points[prev].complexity).max(1) as f64;
        let score = -(eff(cur).ln() - eff(prev).ln()) / dc;
        if best.is_none_or(|(s, _)| score > s) {
            best = Some((score, cur));
        }
    }
    best.map(|(_, i)| i)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(complexity: usize, error: f64) -> Point {
        Point { complexity, error }
    }

    #[test]
    fn front_keeps_the_non_dominated_points_simplest_first() {
        let pts = [
            p(10, 1e-3),
            p(5, 1e-2),
            p(20, 1e-6),
            p(12, 1e-3), // dominated by (10, 1e-3)
            p(30, 1e-7),
            p(25, 1e-5), // dominated by (20, 1e-6)
            p(8, f64::NAN),
        ];
        assert_eq!(front(&pts, 0.0), vec![1, 0, 2, 4]);
    }

    #[test]
    fn round_off_counts_as_the_floor() {
        // The law fits to 1e-31; a bigger candidate reaches 1e-32: not better.
        let pts = [p(5, 1e-3), p(18, 1e-31), p(28, 1e-32)];
        let floor = 1e-20;
        let f = front(&pts, floor);
        assert_eq!(f, vec![0, 1]);
        assert_eq!(pick(&pts, &f, floor, 1.5), Some(1));
    }

    #[test]
    fn the_pick_takes_the_steepest_gain_within_the_window() {
        // Noisy data: errors level off at the noise.
        let pts = [p(3, 1e-2), p(6, 4.3e-6), p(14, 4.1e-6), p(25, 4.0e-6)];
        let f = front(&pts, 0.0);
        assert_eq!(f, vec![0, 1, 2, 3]);
        // Within 1.5 × 4.0e-6: points 1, 2, 3; point 1's drop from point 0 is by far the
        // steepest.
        assert_eq!(pick(&pts, &f, 0.0, 1.5), Some(1));
        // The simplest point within the window is picked outright.
        let flat = [p(4, 1.1e-6), p(9, 1.0e-6)];
        let f = front(&flat, 0.0);
        assert_eq!(pick(&flat, &f, 0.0, 1.5), Some(0));
        assert_eq!(pick(&flat, &[], 0.0, 1.5), None);
    }
}
