//! The device generator's hold (`rac_agent::nets::init`): threads that seed and draw at the same time
//! each get their own seed's stream, and a nested hold does not wait for itself. Alone in its
//! binary, so that no test outside the hold draws beside it.

use burn::tensor::Device;
use burn::tensor::{Distribution, Tensor};
use rac_agent::nets::init::{hold, seeded};

fn draws(dev: &Device, seed: u64) -> Vec<f32> {
    seeded(dev, seed, || {
        let t = Tensor::<1>::random([64], Distribution::Uniform(0.0, 1.0), dev);
        t.into_data().try_to_vec::<f32>().unwrap()
    })
}

#[test]
fn threads_seeding_at_once_each_get_their_own_seeds_stream() {
    let dev = Device::flex();
    let want: Vec<Vec<f32>> = (0..4).map(|s| draws(&dev, s)).collect();
    let got: Vec<Vec<Vec<f32>>> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..4)
            .map(|s| {
                let dev = dev.clone();
                scope.spawn(move || (0..50).map(|_| draws(&dev, s)).collect())
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (s, runs) in got.iter().enumerate() {
        assert!(runs.iter().all(|r| r == &want[s]), "seed {s}: interleaved");
    }
}

#[test]
fn a_nested_hold_does_not_wait_for_itself() {
    let dev = Device::flex();
    let outer = hold();
    let inner = draws(&dev, 3);
    drop(outer);
    assert_eq!(inner, draws(&dev, 3));
}
