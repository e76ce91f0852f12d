//! OpenCV's `cv2.resize(src, (w, h), interpolation=cv2.INTER_AREA)` for a one-channel `u8`
//! image, downscaling by a non-integer factor (210x160 -> 84x84), reproduced step for step so
//! that the frames match Gymnasium's `AtariPreprocessing` byte for byte: OpenCV's
//! `computeResizeAreaTab` weights (f64 geometry, f32 weights) and `ResizeArea_Invoker`'s f32
//! accumulation (a row's horizontal sums, then `sum += beta * row` over the source rows), then
//! `saturate_cast<uchar>` (round half to even, clamp to 0..=255).

/// One weight: destination index, source index, weight.
struct Weight {
    dst: usize,
    src: usize,
    alpha: f32,
}

/// `computeResizeAreaTab(ssize, dsize, cn = 1, scale)`.
fn area_table(ssize: usize, dsize: usize) -> Vec<Weight> {
    // OpenCV's `scale_x = 1. / inv_scale_x` with `inv_scale_x = (double)dsize / ssize`
    // (not `ssize / dsize`: the two can differ in the last bit).
    let scale = 1.0 / (dsize as f64 / ssize as f64);
    let mut tab = Vec::new();
    for dx in 0..dsize {
        let fsx1 = dx as f64 * scale;
        let fsx2 = fsx1 + scale;
        let cell = scale.min(ssize as f64 - fsx1);
        let mut sx1 = fsx1.ceil() as usize;
        let sx2 = (fsx2.floor() as usize).min(ssize - 1);
        sx1 = sx1.min(sx2);
        if sx1 as f64 - fsx1 > 1e-3 {
            tab.push(Weight {
                dst: dx,
                src: sx1 - 1,
                alpha: ((sx1 as f64 - fsx1) / cell) as f32,
            });
        }
        for sx in sx1..sx2 {
            tab.push(Weight {
                dst: dx,
                src: sx,
                alpha: (1.0 / cell) as f32,
            });
        }
        if fsx2 - sx2 as f64 > 1e-3 {
            tab.push(Weight {
                dst: dx,
                src: sx2,
                alpha: ((fsx2 - sx2 as f64).min(1.0).min(cell) / cell) as f32,
            });
        }
    }
    tab
}

fn saturate_u8(v: f32) -> u8 {
    v.round_ties_even().clamp(0.0, 255.0) as u8
}

/// A precomputed area resize from `src_h x src_w` to `dst_h x dst_w`.
pub struct AreaResize {
    src_w: usize,
    dst_w: usize,
    dst_h: usize,
    xtab: Vec<Weight>,
    ytab: Vec<Weight>,
}

impl AreaResize {
    /// For downscaling (`dst <= src` on both axes, not both by integer factors: OpenCV has a
    /// separate path for those, which rac does not use).
    pub fn new(src_h: usize, src_w: usize, dst_h: usize, dst_w: usize) -> Self {
        assert!(dst_h <= src_h && dst_w <= src_w && dst_h > 0 && dst_w > 0);
        assert!(
            !src_h.is_multiple_of(dst_h) || !src_w.is_multiple_of(dst_w),
            "integer-factor area resizes take OpenCV's other path"
        );
        AreaResize {
            src_w,
            dst_w,
            dst_h,
            xtab: area_table(src_w, dst_w),
            ytab: area_table(src_h, dst_h),
        }
    }

    /// Resizes `src` (row-major `src_h * src_w`) into `dst` (`dst_h * dst_w`).
    pub fn apply(&self, src: &[u8], dst: &mut [u8]) {
        let w = self.dst_w;
        assert_eq!(dst.len(), self.dst_h * w);
        let mut buf = vec![0f32; w];
        let mut sum = vec![0f32; w];
        let mut prev_dy = self.ytab[0].dst;
        for y in &self.ytab {
            let row = &src[y.src * self.src_w..(y.src + 1) * self.src_w];
            buf.iter_mut().for_each(|b| *b = 0.0);
            for x in &self.xtab {
                buf[x.dst] += f32::from(row[x.src]) * x.alpha;
            }
            if y.dst != prev_dy {
                for ((d, s), b) in dst[prev_dy * w..(prev_dy + 1) * w]
                    .iter_mut()
                    .zip(sum.iter_mut())
                    .zip(&buf)
                {
                    *d = saturate_u8(*s);
                    *s = y.alpha * b;
                }
                prev_dy = y.dst;
            } else {
                sum.iter_mut()
                    .zip(&buf)
                    .for_each(|(s, b)| *s += y.alpha * b);
            }
        }
        for (d, s) in dst[prev_dy * w..(prev_dy + 1) * w].iter_mut().zip(&sum) {
            *d = saturate_u8(*s);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_of_each_output_cell_sum_to_one() {
        for (s, d) in [(210, 84), (160, 84), (7, 3)] {
            let tab = area_table(s, d);
            for dx in 0..d {
                let total: f32 = tab.iter().filter(|w| w.dst == dx).map(|w| w.alpha).sum();
                assert!((total - 1.0).abs() < 1e-5, "{s}->{d} cell {dx}: {total}");
            }
        }
    }

    #[test]
    fn a_constant_image_stays_constant_and_a_ramp_is_averaged() {
        let r = AreaResize::new(210, 160, 84, 84);
        let mut out = vec![0u8; 84 * 84];
        r.apply(&vec![200u8; 210 * 160], &mut out);
        assert!(out.iter().all(|&v| v == 200));
        // 5 -> 2 columns on one row: cells [0, 2.5) and [2.5, 5) of 0, 10, 20, 30, 40:
        // (0 + 10 + 0.5 * 20) / 2.5 = 8 and (0.5 * 20 + 30 + 40) / 2.5 = 32.
        let r = AreaResize::new(1, 5, 1, 2);
        let mut out = [0u8; 2];
        r.apply(&[0, 10, 20, 30, 40], &mut out);
        assert_eq!(out, [8, 32]);
    }
}
