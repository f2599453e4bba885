//! The methods' coefficients: ROS2S and ROS34PW2 as published (Hairer & Wanner's `alpha`,
//! `Gamma`, `b`, `b_embedded`), and their transformation into the form a step uses
//! ([`Tableau`]: `a`, `c`, `m`, `e`, Hairer & Wanner IV.7.25), which spares each stage a
//! product with the Jacobian. Only numbers, built once per method; `tests/order_conditions.rs`
//! checks from the transformed coefficients that they satisfy their order conditions.

use super::Method;

/// The ROS34PW2 coefficients in the transformed form of Hairer & Wanner (IV.7.25):
/// `(1/(h gamma) - J) u_i = f(t + alpha_i h, x + sum a_ij u_j) + sum c_ij/h u_j + gamma_i h f_t`,
/// `x_new = x + sum m_i u_i`, error estimate `sum e_i u_i`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Tableau {
    pub(super) gamma: f64,
    pub(super) a: [[f64; 4]; 4],
    pub(super) c: [[f64; 4]; 4],
    pub(super) m: [f64; 4],
    pub(super) e: [f64; 4],
    pub(super) alpha_sum: [f64; 4],
    pub(super) gamma_sum: [f64; 4],
    /// Stages used (at most 4) and the embedded solution's order (the controller's exponent
    /// is one over one more than it).
    pub(super) stages: usize,
    pub(super) embedded_order: u32,
}

pub(super) const MAX_STAGES: usize = 4;

impl Tableau {
    /// Rang & Angermann (2005), BIT 45, 761-787, method ROS34PW2.
    pub(super) fn ros34pw2() -> Self {
        let gamma = 4.358_665_215_084_590e-1;
        let alpha = [
            [0.0, 0.0, 0.0, 0.0],
            [8.717_330_430_169_180_1e-1, 0.0, 0.0, 0.0],
            [8.445_706_001_536_942_3e-1, -1.129_906_423_648_418_5e-1, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
        ];
        let gamma_full = [
            [gamma, 0.0, 0.0, 0.0],
            [-8.717_330_430_169_180_1e-1, gamma, 0.0, 0.0],
            [-9.033_805_701_304_408_2e-1, 5.418_067_238_809_532_6e-2, gamma, 0.0],
            [2.421_238_070_609_534_6e-1, -1.223_250_583_904_514_7, 5.452_602_553_351_021_4e-1, gamma],
        ];
        let b =
            [2.421_238_070_609_534_6e-1, -1.223_250_583_904_514_7, 1.545_260_255_335_102_0, 4.358_665_215_084_590_0e-1];
        let b_embedded = [3.781_090_314_581_936_9e-1, -9.604_229_221_242_317_8e-2, 0.5, 2.179_332_607_542_295_0e-1];
        Self::transform(gamma, &alpha, &gamma_full, &b, &b_embedded, 4, 2)
    }

    /// The two-stage, stiffly accurate, L-stable Rosenbrock method of order 2 with
    /// `gamma = 1 - 1/sqrt(2)` and the linearly implicit Euler step as its embedded
    /// solution: stage 2 at `t + h` from `x + k1`, `x_new = x + (1 - gamma) k1 + gamma k2`
    /// (Hairer & Wanner's notation; `b` is the last row of `alpha + Gamma`, hence stiffly
    /// accurate, and with `gamma >= 1/4` A-stable, so L-stable).
    pub(super) fn ros2s() -> Self {
        let gamma = 1.0 - std::f64::consts::FRAC_1_SQRT_2;
        let alpha = [[0.0; 4], [1.0, 0.0, 0.0, 0.0], [0.0; 4], [0.0; 4]];
        // The unused stages keep a unit diagonal so that Gamma stays invertible.
        let gamma_full =
            [[gamma, 0.0, 0.0, 0.0], [-gamma, gamma, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]];
        let b = [1.0 - gamma, gamma, 0.0, 0.0];
        let b_embedded = [1.0, 0.0, 0.0, 0.0];
        Self::transform(gamma, &alpha, &gamma_full, &b, &b_embedded, 2, 1)
    }

    pub(super) fn of(method: Method) -> Self {
        match method {
            Method::Ros2s => Self::ros2s(),
            Method::Ros34pw2 => Self::ros34pw2(),
        }
    }

    fn transform(
        gamma: f64,
        alpha: &[[f64; 4]; 4],
        gamma_full: &[[f64; 4]; 4],
        b: &[f64; 4],
        b_embedded: &[f64; 4],
        stages: usize,
        embedded_order: u32,
    ) -> Self {
        // Inverse of the lower-triangular Gamma by forward substitution.
        let mut inverse = [[0.0; 4]; 4];
        for column in 0..MAX_STAGES {
            for row in 0..MAX_STAGES {
                let mut sum = if row == column { 1.0 } else { 0.0 };
                for k in 0..row {
                    sum -= gamma_full[row][k] * inverse[k][column];
                }
                inverse[row][column] = sum / gamma_full[row][row];
            }
        }
        let mut a = [[0.0; 4]; 4];
        let mut c = [[0.0; 4]; 4];
        let mut m = [0.0; 4];
        let mut e = [0.0; 4];
        for i in 0..MAX_STAGES {
            for j in 0..MAX_STAGES {
                a[i][j] = (0..MAX_STAGES).map(|k| alpha[i][k] * inverse[k][j]).sum();
                c[i][j] = if i == j { 1.0 / gamma } else { 0.0 } - inverse[i][j];
            }
            m[i] = (0..MAX_STAGES).map(|k| b[k] * inverse[k][i]).sum();
            let m_embedded: f64 = (0..MAX_STAGES).map(|k| b_embedded[k] * inverse[k][i]).sum();
            e[i] = m[i] - m_embedded;
        }
        let alpha_sum = std::array::from_fn(|i| alpha[i].iter().sum());
        let gamma_sum = std::array::from_fn(|i| gamma_full[i].iter().sum());
        Self { gamma, a, c, m, e, alpha_sum, gamma_sum, stages, embedded_order }
    }
}
