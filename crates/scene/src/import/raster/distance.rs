//! The widest free spot: an exact Euclidean distance transform, and the cell farthest from
//! everything outside a mask.
//!
//! The automatic start pose of an imported map is the free cell with the largest clearance.
//! The transform is the separable lower envelope of parabolas of Felzenszwalb and Huttenlocher
//! ("Distance Transforms of Sampled Functions", 2012): exact, and linear in the number of cells.

/// The mask cell farthest from every cell outside the mask (the image border counts as
/// outside): `(col, row, clearance_cells)`, where the clearance is from the cell's centre to
/// the nearest outside cell's edge. Ties go to the first cell in row-major order. `None` for an
/// empty mask.
pub fn best_start_cell(mask: &[bool], width: usize, height: usize) -> Option<(usize, usize, f64)> {
    // Pad by one outside cell on every side so the image border is a boundary.
    let (pw, ph) = (width + 2, height + 2);
    let mut outside = vec![true; pw * ph];
    for r in 0..height {
        for c in 0..width {
            outside[(r + 1) * pw + c + 1] = !mask[r * width + c];
        }
    }
    let d2 = squared_distance_transform(&outside, pw, ph);
    let mut best: Option<(usize, usize, f64)> = None;
    for r in 0..height {
        for c in 0..width {
            if !mask[r * width + c] {
                continue;
            }
            let d = d2[(r + 1) * pw + c + 1];
            if best.is_none_or(|(_, _, b)| d > b) {
                best = Some((c, r, d));
            }
        }
    }
    best.map(|(c, r, d)| (c, r, (d.sqrt() - 0.5).max(0.0)))
}

/// Exact squared Euclidean distance (in cells, centre to centre) from every cell to the nearest
/// `feature` cell, by the separable lower-envelope-of-parabolas algorithm of Felzenszwalb and
/// Huttenlocher ("Distance Transforms of Sampled Functions", 2012). Cells far from any feature
/// get a large finite value (1e20), never infinity or NaN.
pub fn squared_distance_transform(feature: &[bool], width: usize, height: usize) -> Vec<f64> {
    const FAR: f64 = 1e20;
    let mut grid: Vec<f64> = feature.iter().map(|&f| if f { 0.0 } else { FAR }).collect();
    let n = width.max(height);
    let mut f = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut v = vec![0usize; n];
    let mut z = vec![0.0; n + 1];
    for c in 0..width {
        for r in 0..height {
            f[r] = grid[r * width + c];
        }
        lower_envelope(&f[..height], &mut d[..height], &mut v, &mut z);
        for r in 0..height {
            grid[r * width + c] = d[r];
        }
    }
    for r in 0..height {
        f[..width].copy_from_slice(&grid[r * width..(r + 1) * width]);
        lower_envelope(&f[..width], &mut d[..width], &mut v, &mut z);
        grid[r * width..(r + 1) * width].copy_from_slice(&d[..width]);
    }
    grid.iter().map(|&x| x.min(FAR)).collect()
}

/// One-dimensional squared distance transform: `d[q] = min_p (q − p)² + f[p]`.
fn lower_envelope(f: &[f64], d: &mut [f64], v: &mut [usize], z: &mut [f64]) {
    let n = f.len();
    if n == 0 {
        return;
    }
    let mut k = 0usize;
    v[0] = 0;
    z[0] = f64::NEG_INFINITY;
    z[1] = f64::INFINITY;
    for q in 1..n {
        let qf = q as f64;
        // z[0] = −∞, so the loop stops at k = 0 at the latest.
        let s = loop {
            let p = v[k];
            let pf = p as f64;
            let s = ((f[q] + qf * qf) - (f[p] + pf * pf)) / (2.0 * (qf - pf));
            if s <= z[k] && k > 0 {
                k -= 1;
            } else {
                break s;
            }
        };
        k += 1;
        v[k] = q;
        z[k] = s;
        z[k + 1] = f64::INFINITY;
    }
    let mut k = 0usize;
    for (q, dq) in d.iter_mut().enumerate() {
        let qf = q as f64;
        while z[k + 1] < qf {
            k += 1;
        }
        let p = v[k] as f64;
        *dq = (qf - p) * (qf - p) + f[v[k]];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_transform_matches_brute_force() {
        let (w, h) = (9, 7);
        let feature: Vec<bool> = (0..w * h).map(|i| i % 11 == 3 || i == 40).collect();
        let d2 = squared_distance_transform(&feature, w, h);
        for (i, &d) in d2.iter().enumerate() {
            let (c, r) = ((i % w) as f64, (i / w) as f64);
            let brute = (0..w * h)
                .filter(|&j| feature[j])
                .map(|j| {
                    let (cj, rj) = ((j % w) as f64, (j / w) as f64);
                    (c - cj).powi(2) + (r - rj).powi(2)
                })
                .fold(f64::INFINITY, f64::min);
            assert!((d - brute).abs() < 1e-9, "cell {i}: {d} vs {brute}");
        }
    }
}
