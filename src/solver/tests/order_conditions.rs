//! The tableaus' order conditions (Hairer & Wanner IV.7), checked from the coefficients the
//! integrator actually uses: a wrong digit in `ros34pw2()` or a slip in `transform` breaks
//! one of them. Also stiff accuracy, `R(inf) = 0` (L-stability), and that ROS2S is no
//! W-method, which is why a kept Jacobian is watched.

use crate::solver::tableau::Tableau;

/// The untransformed coefficients of a tableau, recovered from what the integrator uses
/// (`a`, `c`, `m`, `e`): `Gamma^-1 = diag(1/gamma) - C`, `alpha = A Gamma`, `b = m Gamma`,
/// `b_embedded = (m - e) Gamma` (Hairer & Wanner IV.7.25). Lower-triangular, `stages`
/// square.
struct Untransformed {
    stages: usize,
    gamma: f64,
    /// Strictly lower.
    alpha: [[f64; 4]; 4],
    /// Lower, with `gamma` on the diagonal.
    gamma_full: [[f64; 4]; 4],
    b: [f64; 4],
    b_embedded: [f64; 4],
}

/// Inverse of a lower-triangular `n x n` matrix by forward substitution.
fn lower_inverse(n: usize, matrix: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    let mut inverse = [[0.0; 4]; 4];
    for column in 0..n {
        for row in 0..n {
            let mut sum = if row == column { 1.0 } else { 0.0 };
            for k in 0..row {
                sum -= matrix[row][k] * inverse[k][column];
            }
            inverse[row][column] = sum / matrix[row][row];
        }
    }
    inverse
}

fn untransform(t: &Tableau) -> Untransformed {
    let n = t.stages;
    let mut gamma_inverse = [[0.0; 4]; 4];
    for i in 0..n {
        for j in 0..n {
            gamma_inverse[i][j] = if i == j { 1.0 / t.gamma } else { 0.0 } - t.c[i][j];
        }
    }
    let gamma_full = lower_inverse(n, &gamma_inverse);
    let times = |row: &[f64; 4]| -> [f64; 4] {
        std::array::from_fn(|j| if j < n { (0..n).map(|k| row[k] * gamma_full[k][j]).sum() } else { 0.0 })
    };
    let alpha = std::array::from_fn(|i| if i < n { times(&t.a[i]) } else { [0.0; 4] });
    let embedded: [f64; 4] = std::array::from_fn(|i| t.m[i] - t.e[i]);
    Untransformed { stages: n, gamma: t.gamma, alpha, gamma_full, b: times(&t.m), b_embedded: times(&embedded) }
}

impl Untransformed {
    /// `alpha_i = sum_j alpha_ij`, and `g_i = sum_(j <= i) gamma_ij`.
    fn row_sums(&self) -> ([f64; 4], [f64; 4]) {
        (std::array::from_fn(|i| self.alpha[i].iter().sum()), std::array::from_fn(|i| self.gamma_full[i].iter().sum()))
    }

    /// The residuals of the conditions for order `order` (at most 3) of a Rosenbrock method
    /// (the exact Jacobian) with weights `b`: Hairer & Wanner IV.7, Table 7.1, in
    /// `beta_ij = alpha_ij + gamma_ij`, `beta'_i = sum_(j < i) beta_ij`.
    fn rosenbrock_residuals(&self, b: &[f64; 4], order: usize) -> Vec<f64> {
        let (n, g) = (self.stages, self.gamma);
        let (alpha_sum, _) = self.row_sums();
        let beta = |i: usize, j: usize| self.alpha[i][j] + self.gamma_full[i][j];
        let beta_prime: Vec<f64> = (0..n).map(|i| (0..i).map(|j| beta(i, j)).sum()).collect();
        let sum = |term: &dyn Fn(usize) -> f64| (0..n).map(|i| b[i] * term(i)).sum::<f64>();
        let mut residuals = vec![sum(&|_| 1.0) - 1.0];
        if order >= 2 {
            residuals.push(sum(&|i| beta_prime[i]) - (0.5 - g));
        }
        if order >= 3 {
            residuals.push(sum(&|i| alpha_sum[i] * alpha_sum[i]) - 1.0 / 3.0);
            residuals.push(sum(&|i| (0..i).map(|k| beta(i, k) * beta_prime[k]).sum()) - (1.0 / 6.0 - g + g * g));
        }
        residuals
    }

    /// The same for a W-method, whose matrix `T` is any approximation of the Jacobian: the
    /// elementary differentials with `T` in them must vanish on their own. From the
    /// expansion of `k_i = h f(x + sum alpha_ij k_j) + h T sum gamma_ij k_j`: order 1
    /// `sum b = 1`; order 2 `sum b alpha_i = 1/2` (f'f), `sum b g_i = 0` (T f); order 3
    /// `sum b alpha_i^2 = 1/3` (f''(f, f)), `sum b alpha_ij alpha_j = 1/6` (f'f'f),
    /// `sum b alpha_ij g_j = 0` (f'T f), `sum b gamma_ij alpha_j = 0` (T f'f),
    /// `sum b gamma_ij g_j = 0` (T T f).
    fn w_residuals(&self, b: &[f64; 4], order: usize) -> Vec<f64> {
        let n = self.stages;
        let (alpha_sum, g) = self.row_sums();
        let sum = |term: &dyn Fn(usize) -> f64| (0..n).map(|i| b[i] * term(i)).sum::<f64>();
        let mut residuals = vec![sum(&|_| 1.0) - 1.0];
        if order >= 2 {
            residuals.push(sum(&|i| alpha_sum[i]) - 0.5);
            residuals.push(sum(&|i| g[i]));
        }
        if order >= 3 {
            let alpha = |i: usize, v: &[f64; 4]| (0..n).map(|j| self.alpha[i][j] * v[j]).sum::<f64>();
            let gamma = |i: usize, v: &[f64; 4]| (0..n).map(|j| self.gamma_full[i][j] * v[j]).sum::<f64>();
            residuals.push(sum(&|i| alpha_sum[i] * alpha_sum[i]) - 1.0 / 3.0);
            residuals.push(sum(&|i| alpha(i, &alpha_sum)) - 1.0 / 6.0);
            residuals.push(sum(&|i| alpha(i, &g)));
            residuals.push(sum(&|i| gamma(i, &alpha_sum)));
            residuals.push(sum(&|i| gamma(i, &g)));
        }
        residuals
    }

    /// The stability function at infinity, `R(inf) = 1 - b B^-1 1` with `B = alpha + Gamma`.
    fn stability_at_infinity(&self) -> f64 {
        let n = self.stages;
        let mut beta = [[0.0; 4]; 4];
        for i in 0..n {
            for j in 0..n {
                beta[i][j] = self.alpha[i][j] + self.gamma_full[i][j];
            }
        }
        let inverse = lower_inverse(n, &beta);
        1.0 - (0..n).map(|i| self.b[i] * (0..n).map(|j| inverse[i][j]).sum::<f64>()).sum::<f64>()
    }

    /// Stiffly accurate: `b` is the last row of `alpha + Gamma` (the solution is the last
    /// stage's point).
    fn stiffly_accurate(&self) -> bool {
        let last = self.stages - 1;
        (0..self.stages).all(|j| (self.b[j] - (self.alpha[last][j] + self.gamma_full[last][j])).abs() < 1e-14)
    }
}

fn largest(residuals: &[f64]) -> f64 {
    residuals.iter().fold(0.0, |worst, r| worst.max(r.abs()))
}

#[test]
fn the_tableaus_satisfy_their_order_conditions_from_their_coefficients() {
    // From the coefficients the integrator actually uses (a wrong digit in `ros34pw2()` or
    // a slip in `transform` breaks one of these), the conditions of Hairer & Wanner IV.7.
    let ros2s = untransform(&Tableau::ros2s());
    let ros34pw2 = untransform(&Tableau::ros34pw2());
    for (name, tableau) in [("ROS2S", &Tableau::ros2s()), ("ROS34PW2", &Tableau::ros34pw2())] {
        // The time coefficients are the row sums (t + alpha_i h, gamma_i h f_t).
        let untransformed = untransform(tableau);
        let (alpha_sum, gamma_sum) = untransformed.row_sums();
        for i in 0..tableau.stages {
            assert!((tableau.alpha_sum[i] - alpha_sum[i]).abs() < 1e-14, "{name} alpha_{i}");
            assert!((tableau.gamma_sum[i] - gamma_sum[i]).abs() < 1e-14, "{name} gamma_{i}");
            assert!((untransformed.gamma_full[i][i] - tableau.gamma).abs() < 1e-14, "{name} gamma_{i}{i}");
        }
        // Stiffly accurate and L-stable: R(inf) = 0.
        assert!(untransformed.stiffly_accurate(), "{name}");
        assert!(
            untransformed.stability_at_infinity().abs() < 1e-14,
            "{name}: R(inf) {}",
            untransformed.stability_at_infinity()
        );
    }
    // ROS2S: order 2 with the exact Jacobian, and not 3; its embedded solution order 1 and
    // not 2 (the controller's exponent 1/2 assumes it). gamma = 1 - 1/sqrt 2 >= 1/4: A-stable.
    assert!(largest(&ros2s.rosenbrock_residuals(&ros2s.b, 2)) < 1e-15, "{:?}", ros2s.rosenbrock_residuals(&ros2s.b, 2));
    assert!(largest(&ros2s.rosenbrock_residuals(&ros2s.b, 3)) > 1e-3);
    assert!(largest(&ros2s.rosenbrock_residuals(&ros2s.b_embedded, 1)) < 1e-15);
    assert!(largest(&ros2s.rosenbrock_residuals(&ros2s.b_embedded, 2)) > 1e-3);
    assert!(ros2s.gamma >= 0.25);
    // And it is no W-method: with another matrix than the Jacobian its order is 1 (sum b g
    // = gamma (1 - gamma) = 0.207, not 0), which is why a kept Jacobian is watched.
    assert!(largest(&ros2s.w_residuals(&ros2s.b, 1)) < 1e-15);
    assert!((ros2s.w_residuals(&ros2s.b, 2)[2] - ros2s.gamma * (1.0 - ros2s.gamma)).abs() < 1e-15);
    // ROS34PW2: order 3 as a Rosenbrock method and as a W-method, embedded order 2 as both
    // (Rang & Angermann 2005); the coefficients are given to 17 digits.
    for (what, residuals) in [
        ("Rosenbrock order 3", ros34pw2.rosenbrock_residuals(&ros34pw2.b, 3)),
        ("W order 3", ros34pw2.w_residuals(&ros34pw2.b, 3)),
        ("embedded, Rosenbrock order 2", ros34pw2.rosenbrock_residuals(&ros34pw2.b_embedded, 2)),
        ("embedded, W order 2", ros34pw2.w_residuals(&ros34pw2.b_embedded, 2)),
    ] {
        assert!(largest(&residuals) < 1e-14, "ROS34PW2 {what}: {residuals:?}");
    }
    assert!(largest(&ros34pw2.rosenbrock_residuals(&ros34pw2.b_embedded, 3)) > 1e-3, "the embedded order is 2, not 3");
}
