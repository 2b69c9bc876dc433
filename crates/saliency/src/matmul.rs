//! Safe, single-threaded wrappers around the `gemm` crate's matrix product for the three shapes
//! the network needs (paper section 4.2: forward propagation and equations 6 and 9 as batched
//! products). All matrices are dense row-major slices; every call checks the slice lengths before
//! handing raw pointers to `gemm`, which is the only unsafe code in the crate.
//!
//! Calls are single-threaded on purpose: the callers split a batch across the cores themselves,
//! which is faster on these small shapes than the library's own threading (../shared/docs/crates.md)
//! and makes the summation order, hence the result, independent of the thread count.

#![allow(unsafe_code)]

use crate::real::Real;

fn check(name: &str, len: usize, rows: usize, cols: usize) {
    assert!(
        len >= rows * cols,
        "{name}: a slice of {len} values cannot hold {rows} x {cols}"
    );
}

/// `c (m x n) = a (m x k) * b^T`, with `b` stored as n x k; adds to `c` when `accumulate`.
pub fn a_bt<T: Real>(
    m: usize,
    n: usize,
    k: usize,
    a: &[T],
    b: &[T],
    c: &mut [T],
    accumulate: bool,
) {
    check("a", a.len(), m, k);
    check("b", b.len(), n, k);
    check("c", c.len(), m, n);
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        if !accumulate {
            c[..m * n].fill(T::ZERO);
        }
        return;
    }
    // SAFETY: the lengths were checked above for the strides given: a is read at
    // i*k + p (i < m, p < k), b at j*k + p (j < n), c written at i*n + j.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            c.as_mut_ptr(),
            1,
            n as isize,
            accumulate,
            a.as_ptr(),
            1,
            k as isize,
            b.as_ptr(),
            k as isize,
            1,
            T::ONE,
            T::ONE,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
    }
}

/// `c (m x n) = a (m x k) * b (k x n)`.
pub fn a_b<T: Real>(m: usize, n: usize, k: usize, a: &[T], b: &[T], c: &mut [T]) {
    check("a", a.len(), m, k);
    check("b", b.len(), k, n);
    check("c", c.len(), m, n);
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        c[..m * n].fill(T::ZERO);
        return;
    }
    // SAFETY: a read at i*k + p, b at p*n + j, c written at i*n + j, all within the checked lengths.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            c.as_mut_ptr(),
            1,
            n as isize,
            false,
            a.as_ptr(),
            1,
            k as isize,
            b.as_ptr(),
            1,
            n as isize,
            T::ONE,
            T::ONE,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
    }
}

/// `c (m x n) = a^T * b`, with `a` stored as k x m and `b` as k x n; adds to `c` when
/// `accumulate`.
pub fn at_b<T: Real>(
    m: usize,
    n: usize,
    k: usize,
    a: &[T],
    b: &[T],
    c: &mut [T],
    accumulate: bool,
) {
    check("a", a.len(), k, m);
    check("b", b.len(), k, n);
    check("c", c.len(), m, n);
    if m == 0 || n == 0 {
        return;
    }
    if k == 0 {
        if !accumulate {
            c[..m * n].fill(T::ZERO);
        }
        return;
    }
    // SAFETY: a read at p*m + i, b at p*n + j, c written at i*n + j, within the checked lengths.
    unsafe {
        gemm::gemm(
            m,
            n,
            k,
            c.as_mut_ptr(),
            1,
            n as isize,
            accumulate,
            a.as_ptr(),
            m as isize,
            1,
            b.as_ptr(),
            1,
            n as isize,
            T::ONE,
            T::ONE,
            false,
            false,
            false,
            gemm::Parallelism::None,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(
        m: usize,
        n: usize,
        k: usize,
        a: impl Fn(usize, usize) -> f64,
        b: impl Fn(usize, usize) -> f64,
    ) -> Vec<f64> {
        let mut c = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                c[i * n + j] = (0..k).map(|p| a(i, p) * b(p, j)).sum();
            }
        }
        c
    }

    fn data(len: usize, salt: u64) -> Vec<f64> {
        (0..len)
            .map(|i| (((i as u64 * 2654435761 + salt * 97) % 1000) as f64) / 500.0 - 1.0)
            .collect()
    }

    #[test]
    fn the_three_products_match_a_naive_loop() {
        let (m, n, k) = (7, 5, 11);
        let a = data(m * k, 1);
        let b = data(n * k, 2);
        let mut c = vec![0.0; m * n];
        a_bt(m, n, k, &a, &b, &mut c, false);
        let want = naive(m, n, k, |i, p| a[i * k + p], |p, j| b[j * k + p]);
        for (x, y) in c.iter().zip(&want) {
            assert!((x - y).abs() < 1e-12);
        }
        // Accumulating adds the product again.
        a_bt(m, n, k, &a, &b, &mut c, true);
        for (x, y) in c.iter().zip(&want) {
            assert!((x - 2.0 * y).abs() < 1e-12);
        }

        let b2 = data(k * n, 3);
        let mut c = vec![0.0; m * n];
        a_b(m, n, k, &a, &b2, &mut c);
        let want = naive(m, n, k, |i, p| a[i * k + p], |p, j| b2[p * n + j]);
        for (x, y) in c.iter().zip(&want) {
            assert!((x - y).abs() < 1e-12);
        }

        let at = data(k * m, 4);
        let mut c = vec![0.0; m * n];
        at_b(m, n, k, &at, &b2, &mut c, false);
        let want = naive(m, n, k, |i, p| at[p * m + i], |p, j| b2[p * n + j]);
        for (x, y) in c.iter().zip(&want) {
            assert!((x - y).abs() < 1e-12);
        }
    }
}
