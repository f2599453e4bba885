//! Memory of the film face-table cache over a sweep (issue 12, item 7): one process builds
//! 2 000 distinct ring faces through `Simulation::new`, the path every FMU instance takes
//! (each simulation varies all three rings' faces: barrel crown height, taper angle, rail
//! width, so each brings three new faces), drops each simulation as a sweep worker does,
//! and prints the peak resident set size (`VmHWM` of `/proc/self/status`) after 100, 500,
//! 1 000 and 2 000 faces. With the cache bounded at `FACE_CACHE_CAPACITY` faces it stays
//! flat: 12.4 MB at each (64 faces cached). With the capacity raised past the sweep (what
//! the old, unbounded cache did) it grows by 147 kB a face: 17.3 MB at 100 faces, 46.7 MB
//! at 300, so about 300 MB at 2 000.
//!
//! Run: `cargo run --release --example face_cache_memory [-- --faces N]`. Linux only
//! (`/proc`). A benchmark, not a test: the figures depend on the allocator and the machine.

use std::time::Instant;

use ringpack::cosim::{Inputs, Parameters, Simulation};
use ringpack::model::film::{FACE_CACHE, FACE_CACHE_CAPACITY};
use ringpack::model::RING_COUNT;

/// A field of `/proc/self/status` in kB.
fn status_kilobytes(field: &str) -> u64 {
    let status = std::fs::read_to_string("/proc/self/status").expect("/proc/self/status (Linux only)");
    status
        .lines()
        .find_map(|line| line.strip_prefix(field)?.trim().strip_suffix("kB")?.trim().parse().ok())
        .unwrap_or_else(|| panic!("no {field} in /proc/self/status"))
}

/// Parameters whose three ring faces all differ from those of every other `index`.
fn distinct_faces(index: usize) -> Parameters {
    let mut parameters = Parameters::default();
    let k = index as f64;
    parameters.rings[0].crown_height = 3e-6 + k * 1e-9;
    parameters.rings[1].taper_angle = 0.5f64.to_radians() + k * 1e-6;
    parameters.rings[2].rail_width = 0.25e-3 + k * 1e-8;
    parameters
}

fn main() {
    let arguments: Vec<String> = std::env::args().collect();
    let faces: usize = arguments
        .iter()
        .position(|a| a == "--faces")
        .and_then(|i| arguments.get(i + 1))
        .map_or(2000, |n| n.parse().expect("--faces N"));
    let mut checkpoints: Vec<usize> = [100, 500, 1000, 2000].into_iter().filter(|&c| c < faces).collect();
    checkpoints.push(faces);
    println!("face-table cache: capacity {FACE_CACHE_CAPACITY} faces; {faces} distinct faces via Simulation::new");
    println!("peak RSS before the first face: {:.1} MB", status_kilobytes("VmHWM:") as f64 / 1024.0);
    println!("{:>6} {:>14} {:>12} {:>14} {:>16}", "faces", "peak RSS (MB)", "RSS (MB)", "cached faces", "ms per face");
    let start = Instant::now();
    let mut built = 0;
    let mut index = 0;
    while built < faces {
        let simulation = Simulation::new(distinct_faces(index), Inputs::default(), 0.0).expect("parameters in range");
        // A worker drops its instance; the tables it held go with it unless still cached.
        drop(simulation);
        let before = built;
        built += RING_COUNT;
        index += 1;
        for &checkpoint in checkpoints.iter().filter(|&&c| c > before && c <= built) {
            println!(
                "{:>6} {:>14.1} {:>12.1} {:>14} {:>16.1}",
                checkpoint,
                status_kilobytes("VmHWM:") as f64 / 1024.0,
                status_kilobytes("VmRSS:") as f64 / 1024.0,
                FACE_CACHE.len(),
                start.elapsed().as_secs_f64() * 1e3 / built as f64,
            );
        }
    }
}
