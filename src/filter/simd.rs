//! The filters' inner loop, acc[i] += w · src[i], compiled twice: for the
//! baseline target and with AVX2 (chosen at run time). Both do the same IEEE
//! multiply and add per element (no fused multiply-add), so the results are
//! bit-identical either way.

#[inline(always)]
fn axpy_portable(acc: &mut [f32], src: &[f32], w: f32) {
    for (a, &v) in acc.iter_mut().zip(src) {
        *a += w * v;
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn axpy_avx2(acc: &mut [f32], src: &[f32], w: f32) {
    axpy_portable(acc, src, w)
}

/// acc[i] += w · src[i] over the shorter of the two slices.
#[inline]
pub(crate) fn axpy(acc: &mut [f32], src: &[f32], w: f32) {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU supports AVX2 (checked just above).
        return unsafe { axpy_avx2(acc, src, w) };
    }
    axpy_portable(acc, src, w)
}

/// out[i] = [x[i], y[i], z[i]]: three component rows into interleaved
/// vectors, four at a time with SSE shuffles on x86-64. With `stream` the
/// stores bypass the cache (for outputs far larger than it: the write-allocate
/// read of every output line is saved); the caller then calls [`store_fence`]
/// before the results are read elsewhere.
pub(crate) fn interleave3(x: &[f32], y: &[f32], z: &[f32], out: &mut [[f32; 3]], stream: bool) {
    let n = out.len();
    assert!(x.len() >= n && y.len() >= n && z.len() >= n);
    let mut i = 0;
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::*;
        if stream {
            // Streaming stores need 16-byte alignment: 12·i reaches it within 4.
            while i < n && !(out.as_ptr().wrapping_add(i) as usize).is_multiple_of(16) {
                out[i] = [x[i], y[i], z[i]];
                i += 1;
            }
        }
        while i + 4 <= n {
            // SAFETY: SSE is part of the x86-64 baseline; elements i..i + 4 exist
            // in every row and out[i..i + 4] is 12 contiguous floats, 16-byte
            // aligned when streaming (ensured above; 48 bytes per step).
            unsafe {
                let xv = _mm_loadu_ps(x.as_ptr().add(i));
                let yv = _mm_loadu_ps(y.as_ptr().add(i));
                let zv = _mm_loadu_ps(z.as_ptr().add(i));
                let a = _mm_unpacklo_ps(xv, yv); // x0 y0 x1 y1
                let b = _mm_unpackhi_ps(xv, yv); // x2 y2 x3 y3
                let c = _mm_shuffle_ps::<160>(zv, a); // z0 z0 x1 x1
                let o0 = _mm_shuffle_ps::<132>(a, c); // x0 y0 z0 x1
                let d = _mm_shuffle_ps::<95>(a, zv); // y1 y1 z1 z1
                let o1 = _mm_shuffle_ps::<72>(d, b); // y1 z1 x2 y2
                let e = _mm_shuffle_ps::<170>(zv, b); // z2 z2 x3 x3
                let f = _mm_shuffle_ps::<255>(b, zv); // y3 y3 z3 z3
                let o2 = _mm_shuffle_ps::<136>(e, f); // z2 x3 y3 z3
                let p = out.as_mut_ptr().add(i).cast::<f32>();
                if stream {
                    _mm_stream_ps(p, o0);
                    _mm_stream_ps(p.add(4), o1);
                    _mm_stream_ps(p.add(8), o2);
                } else {
                    _mm_storeu_ps(p, o0);
                    _mm_storeu_ps(p.add(4), o1);
                    _mm_storeu_ps(p.add(8), o2);
                }
            }
            i += 4;
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = stream;
    for j in i..n {
        out[j] = [x[j], y[j], z[j]];
    }
}

/// Orders streaming stores before later stores (call once per task).
pub(crate) fn store_fence() {
    // SAFETY: SSE is part of the x86-64 baseline.
    #[cfg(target_arch = "x86_64")]
    unsafe {
        std::arch::x86_64::_mm_sfence()
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn interleaves() {
        let x: Vec<f32> = (0..11).map(|i| i as f32).collect();
        let y: Vec<f32> = x.iter().map(|v| v + 100.0).collect();
        let z: Vec<f32> = x.iter().map(|v| v + 200.0).collect();
        for stream in [false, true] {
            // Outputs at every offset from 16-byte alignment.
            for start in 0..4 {
                let mut buf = [[0.0; 3]; 15];
                let out = &mut buf[start..start + 11];
                super::interleave3(&x, &y, &z, out, stream);
                super::store_fence();
                for (i, o) in out.iter().enumerate() {
                    assert_eq!(*o, [x[i], y[i], z[i]]);
                }
            }
        }
    }
}
