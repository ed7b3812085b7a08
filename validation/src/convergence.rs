//! Mesh-refinement studies and their table, in the style of deal.II's
//! convergence tables: for each quantity, the error on each mesh and the
//! observed order `ln(e_{k-1}/e_k) / ln(h_{k-1}/h_k)` (log2 of the error
//! ratio when the mesh is halved).

use serde::Serialize;

/// One mesh of a study.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// Number of elements.
    pub elements: usize,
    /// Largest element size, m (the `h` of the order).
    pub h: f64,
    /// The error measure of the series (relative unless stated).
    pub error: f64,
    /// Observed order against the previous row (None on the first).
    pub order: Option<f64>,
}

/// What a series must show to pass.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Criteria {
    /// Expected asymptotic order (None: no order is claimed, e.g. an exact case).
    pub expected_order: Option<f64>,
    /// Every observed order between two errors above `floor` must be at
    /// least this.
    pub min_order: f64,
    /// Round-off floor: an error at or below `floor * eps * N^2` (eps the
    /// f64 machine epsilon) on a mesh of `N` elements is round-off, not
    /// discretisation error, and takes no part in the order check. The
    /// stiffness has condition number O(N^2), so round-off in the solve
    /// grows like `eps N^2`; `floor` is its measured constant.
    pub floor: f64,
    /// `(N, tol)`: the error at `N` elements must be `<= tol`.
    pub tolerance_at: Option<(usize, f64)>,
    /// Every error must be `<= this` (exact cases).
    pub max_error: Option<f64>,
    /// Mesh pairs whose coarser mesh has fewer elements than this are
    /// pre-asymptotic: reported, not checked for order.
    pub asymptotic_from: usize,
    /// Check the least-squares order over all rows against this minimum
    /// instead of each successive order (free-boundary problems, whose
    /// error oscillates with the edge's position inside its cell).
    pub fitted_min: Option<f64>,
}

impl Criteria {
    /// Order `p` expected, asymptotically; the measured order may dip at
    /// most `slack` below it; errors below `floor eps N^2` are round-off.
    pub fn order(p: f64, slack: f64, floor: f64) -> Self {
        Self {
            expected_order: Some(p),
            min_order: p - slack,
            floor,
            tolerance_at: None,
            max_error: None,
            asymptotic_from: 0,
            fitted_min: None,
        }
    }

    /// The least-squares order over all rows must be at least `p_min`.
    pub fn fitted(p_min: f64) -> Self {
        Self {
            expected_order: None,
            min_order: 0.0,
            floor: 0.0,
            tolerance_at: None,
            max_error: None,
            asymptotic_from: 0,
            fitted_min: Some(p_min),
        }
    }

    /// An exact case: every error below `tol`.
    pub fn exact(tol: f64) -> Self {
        Self {
            expected_order: None,
            min_order: 0.0,
            floor: 0.0,
            tolerance_at: None,
            max_error: Some(tol),
            asymptotic_from: 0,
            fitted_min: None,
        }
    }

    /// The round-off floor on a mesh of `n` elements.
    pub fn floor_at(&self, n: usize) -> f64 {
        self.floor * f64::EPSILON * (n as f64).powi(2)
    }

    /// Checks orders only from meshes with at least `n` elements.
    pub fn from_elements(mut self, n: usize) -> Self {
        self.asymptotic_from = n;
        self
    }

    /// Adds a tolerance at a given mesh.
    pub fn with_tolerance_at(mut self, n: usize, tol: f64) -> Self {
        self.tolerance_at = Some((n, tol));
        self
    }
}

/// One quantity of one case over the mesh sequence.
#[derive(Debug, Clone, Serialize)]
pub struct Series {
    pub case: String,
    pub quantity: String,
    pub rows: Vec<Row>,
    pub criteria: Criteria,
    /// The order fitted over the rows above the floor (least squares in log-log).
    pub fitted_order: Option<f64>,
    pub passed: bool,
    /// Why it failed, empty when it passed.
    pub detail: String,
}

impl Series {
    /// Builds a series from `(elements, h, error)` triples and checks it.
    pub fn new(case: &str, quantity: &str, data: &[(usize, f64, f64)], criteria: Criteria) -> Self {
        let mut rows: Vec<Row> = data
            .iter()
            .map(|&(elements, h, error)| Row {
                elements,
                h,
                error,
                order: None,
            })
            .collect();
        for k in 1..rows.len() {
            let (a, b) = (&rows[k - 1], &rows[k]);
            // No order between equal sizes (a series of repeated checks).
            if a.error > 0.0 && b.error > 0.0 && a.h != b.h {
                rows[k].order = Some((a.error / b.error).ln() / (a.h / b.h).ln());
            }
        }
        let mut s = Self {
            case: case.into(),
            quantity: quantity.into(),
            rows,
            criteria,
            fitted_order: None,
            passed: true,
            detail: String::new(),
        };
        s.check();
        s
    }

    fn check(&mut self) {
        let c = self.criteria;
        let mut why = Vec::new();
        for r in &self.rows {
            if !r.error.is_finite() {
                why.push(format!("error at N = {} is {}", r.elements, r.error));
            }
        }
        let above: Vec<&Row> = self
            .rows
            .iter()
            .filter(|r| r.error > c.floor_at(r.elements))
            .collect();
        if above.len() >= 2 {
            let xs: Vec<f64> = above.iter().map(|r| r.h.ln()).collect();
            let ys: Vec<f64> = above.iter().map(|r| r.error.ln()).collect();
            let n = xs.len() as f64;
            let (mx, my) = (xs.iter().sum::<f64>() / n, ys.iter().sum::<f64>() / n);
            let sxy: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
            let sxx: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
            self.fitted_order = (sxx > 0.0).then(|| sxy / sxx);
        }
        if c.expected_order.is_some() {
            let mut pairs = 0;
            for k in 1..self.rows.len() {
                let (a, b) = (&self.rows[k - 1], &self.rows[k]);
                if a.error > c.floor_at(a.elements)
                    && b.error > c.floor_at(b.elements)
                    && a.elements >= c.asymptotic_from
                {
                    pairs += 1;
                    let o = b.order.unwrap_or(f64::NAN);
                    #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail too
                    if !(o >= c.min_order) {
                        why.push(format!(
                            "observed order {o:.3} from N = {} to {} is below {:.2}",
                            a.elements, b.elements, c.min_order
                        ));
                    }
                }
            }
            if pairs < 2 {
                why.push(format!(
                    "fewer than 2 asymptotic mesh pairs have errors above the round-off floor {} eps N^2",
                    c.floor
                ));
            }
        }
        if let Some(p_min) = c.fitted_min {
            match self.fitted_order {
                Some(p) if p >= p_min => {}
                Some(p) => why.push(format!("fitted order {p:.3} is below {p_min:.2}")),
                None => why.push("no order could be fitted".into()),
            }
        }
        if let Some((n, tol)) = c.tolerance_at {
            match self.rows.iter().find(|r| r.elements == n) {
                Some(r) if r.error <= tol => {}
                Some(r) => why.push(format!("error {:.3e} at N = {n} exceeds {tol:e}", r.error)),
                None => why.push(format!("no mesh with N = {n} in the study")),
            }
        }
        if let Some(tol) = c.max_error {
            for r in &self.rows {
                #[allow(clippy::neg_cmp_op_on_partial_ord)] // NaN must fail too
                if !(r.error <= tol) {
                    why.push(format!(
                        "error {:.3e} at N = {} exceeds {tol:e}",
                        r.error, r.elements
                    ));
                }
            }
        }
        self.passed = why.is_empty();
        self.detail = why.join("; ");
    }
}

/// One row of a convergence table: the case and quantity on a series' first
/// row, the verdict on its last.
#[derive(Debug, Clone, PartialEq)]
pub struct TableRow<'a> {
    pub case: &'a str,
    pub quantity: &'a str,
    pub elements: usize,
    pub error: f64,
    /// The observed order from the row before, or "-".
    pub order: String,
    pub check: String,
}

impl Series {
    /// The rows of this series in a convergence table.
    pub fn table_rows(&self) -> Vec<TableRow<'_>> {
        let last = self.rows.len().saturating_sub(1);
        self.rows
            .iter()
            .enumerate()
            .map(|(k, r)| TableRow {
                case: if k == 0 { &self.case } else { "" },
                quantity: if k == 0 { &self.quantity } else { "" },
                elements: r.elements,
                error: r.error,
                order: r
                    .order
                    .map(|o| format!("{o:.2}"))
                    .unwrap_or_else(|| "-".into()),
                check: if k == last {
                    self.verdict()
                } else {
                    String::new()
                },
            })
            .collect()
    }

    /// "pass (fit p)" or "FAIL (fit p): why", the table's check column.
    pub fn verdict(&self) -> String {
        let fit = self
            .fitted_order
            .map(|o| format!(" (fit {o:.2})"))
            .unwrap_or_default();
        if self.passed {
            format!("pass{fit}")
        } else {
            format!("FAIL{fit}: {}", self.detail)
        }
    }
}

/// Renders series as a plain-text convergence table.
pub fn table(series: &[Series]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{:<26} {:<26} {:>6} {:>12} {:>7}  check",
        "case", "quantity", "N", "error", "order"
    );
    for s in series {
        for r in s.table_rows() {
            let _ = writeln!(
                out,
                "{:<26} {:<26} {:>6} {:>12.3e} {:>7}  {}",
                r.case, r.quantity, r.elements, r.error, r.order, r.check
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orders_of_a_synthetic_second_order_sequence() {
        let data: Vec<(usize, f64, f64)> = [8usize, 16, 32, 64]
            .iter()
            .map(|&n| (n, 1.0 / n as f64, 3.0 / (n * n) as f64))
            .collect();
        let s = Series::new("c", "q", &data, Criteria::order(2.0, 0.1, 1.0));
        assert!(s.passed, "{}", s.detail);
        for r in &s.rows[1..] {
            assert!((r.order.unwrap() - 2.0).abs() < 1e-12);
        }
        assert!((s.fitted_order.unwrap() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn a_first_order_sequence_fails_a_second_order_claim() {
        let data: Vec<(usize, f64, f64)> = [8usize, 16, 32]
            .iter()
            .map(|&n| (n, 1.0 / n as f64, 1.0 / n as f64))
            .collect();
        let s = Series::new("c", "q", &data, Criteria::order(2.0, 0.1, 1.0));
        assert!(!s.passed);
        assert!(s.detail.contains("below 1.90"), "{}", s.detail);
    }

    #[test]
    fn repeated_checks_of_one_size_have_no_order() {
        let s = Series::new(
            "repeat",
            "q",
            &[(0, 1.0, 2e-8), (1, 1.0, 4e-8), (2, 1.0, 3e-8)],
            Criteria::exact(1e-6),
        );
        assert!(s.passed, "{}", s.detail);
        assert!(s.rows.iter().all(|r| r.order.is_none()));
        assert_eq!(s.fitted_order, None);
    }

    #[test]
    fn tolerance_and_exact_checks() {
        let data = [(8, 0.1, 1e-3), (16, 0.05, 2.5e-4)];
        let s = Series::new(
            "c",
            "q",
            &data,
            Criteria::order(2.0, 0.1, 0.0).with_tolerance_at(16, 1e-4),
        );
        assert!(!s.passed && s.detail.contains("exceeds"));
        let e = Series::new(
            "c",
            "q",
            &[(8, 0.1, 1e-16), (16, 0.05, 3e-16)],
            Criteria::exact(1e-14),
        );
        assert!(e.passed);
    }
}
