//! Throughput: samples per second per core of whole renders, and Mrays per CPU-second of the
//! BVH, on four scenes (conventions §5 for how to compare the numbers):
//!
//! * `copper`: tests/fixtures/mitsuba/rgb_copper.toml (a rough copper sphere on a floor);
//! * `plastic-copper`: tools/bench/scenes/plastic_copper.xml (rough plastic beside rough copper);
//! * `default`: scenes/default.toml (four spheres, two lights, ambient);
//! * `mesh`: a generated displaced icosphere (level 8: 1,310,720 triangles, vertex normals) in
//!   rough copper on a floor under a low point light, so its bumps shadow each other. The PLY
//!   and its Mitsuba XML are written to a temporary folder (`--emit DIR` writes them there and
//!   exits: tools/bench/vs_mitsuba.py renders the same files).
//!
//! Every scene renders at `--size`² pixels (default 256) and its own spp (`--spp N` overrides),
//! in the scene's spectral mode, with 1 and 2 threads; each row is the median of `--runs` runs
//! (default 3). Columns: render seconds (`seconds.render`, wall), samples per CPU-second (the
//! CPU time of the render's worker threads: process CPU minus the calling thread, which does
//! the BVH build, plan and precompute), samples per wall-second per thread, and the 2-thread
//! efficiency `wall(1) / (2 wall(2))` (only meaningful on an idle machine).
//!
//! BVH rows (1 thread, CPU time of the calling thread): closest-hit camera rays through the
//! mesh scene's pixel centres in 16×16 tiles (`World::intersect`, full hit record), shadow rays
//! from every camera hit to the light (`World::occluded`, any hit), and incoherent rays between
//! random points around the model. The camera and shadow rays are also traced in packets of
//! eight consecutive rays (`World::intersect_packet`, `World::occluded_by_meshes`, as the
//! renderer's packets are; their answers are checked against the single rays').
//!
//! `--bvh-hash` also prints a hash of the bits of every BVH row's answers (hit records and shadow
//! results), to check that a BVH change finds the same hits.
//!
//! `cargo bench --bench throughput [-- --size 256 --runs 3 --only copper,mesh,bvh --level 8 --bvh-hash]`

use std::path::{Path, PathBuf};

use glam::{DVec3, Vec3};
use prism::geometry::{Hit, Ray, icosphere};
use prism::render::{self, RenderOptions};
use prism::scene::{self, Scene};

fn args() -> Vec<String> {
    std::env::args().collect()
}

fn arg(name: &str) -> Option<String> {
    let a = args();
    a.iter().position(|x| x == name).and_then(|i| a.get(i + 1)).cloned()
}

fn arg_u32(name: &str, default: u32) -> u32 {
    arg(name).and_then(|v| v.parse().ok()).unwrap_or(default)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn clock(id: libc::clockid_t) -> f64 {
    let mut t = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes one timespec through a valid pointer.
    let rc = unsafe { libc::clock_gettime(id, &mut t) };
    assert_eq!(rc, 0, "clock_gettime");
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// CPU seconds of the calling thread.
fn thread_cpu() -> f64 {
    clock(libc::CLOCK_THREAD_CPUTIME_ID)
}

/// CPU seconds of the whole process (every thread).
fn process_cpu() -> f64 {
    clock(libc::CLOCK_PROCESS_CPUTIME_ID)
}

/// The bumps of the mesh scene's icosphere (radius scale for a unit direction): slopes up to
/// about 1, so a low light leaves the far sides of the bumps in shadow.
fn bumps(d: DVec3) -> f64 {
    1.0 + 0.04 * (23.0 * d.x).sin() * (19.0 * d.y).sin() * (17.0 * d.z).sin()
        + 0.02 * (61.0 * d.x + 3.0 * d.z).sin()
}

/// Write the displaced icosphere as a binary little-endian PLY with vertex normals.
fn write_ply(path: &Path, level: u32) -> usize {
    let m = icosphere(Vec3::ZERO, 1.0, level, bumps);
    let normals = m.normals.clone().expect("icosphere has normals");
    let mut b = format!(
        "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty float x\nproperty float y\n\
         property float z\nproperty float nx\nproperty float ny\nproperty float nz\nelement face {}\n\
         property list uchar int vertex_indices\nend_header\n",
        m.positions.len(),
        m.indices.len()
    )
    .into_bytes();
    for (p, n) in m.positions.iter().zip(&normals) {
        for v in [p.x, p.y, p.z, n.x, n.y, n.z] {
            b.extend_from_slice(&v.to_le_bytes());
        }
    }
    for t in &m.indices {
        b.push(3);
        for &i in t {
            b.extend_from_slice(&(i as i32).to_le_bytes());
        }
    }
    std::fs::write(path, b).expect("write PLY");
    m.indices.len()
}

/// The mesh scene's Mitsuba XML (read by prism and by Mitsuba 3).
const MESH_XML: &str = r#"<?xml version="1.0" encoding="utf-8"?>
<!-- Throughput scene "mesh" (benches/throughput.rs): a displaced icosphere in rough copper on a
     diffuse floor, lit from low on the side so that its bumps shadow each other. -->
<scene version="3.0.0">
    <default name="spp" value="4"/>
    <default name="res" value="256"/>
    <default name="sampler" value="multijitter"/>
    <integrator type="direct">
        <integer name="emitter_samples" value="1"/>
        <integer name="bsdf_samples" value="0"/>
    </integrator>
    <sensor type="perspective">
        <float name="fov" value="40"/>
        <transform name="to_world">
            <lookat origin="0.4, 1.2, 3.4" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <sampler type="$sampler">
            <integer name="sample_count" value="$spp"/>
        </sampler>
        <film type="hdrfilm">
            <integer name="width" value="$res"/>
            <integer name="height" value="$res"/>
            <string name="pixel_format" value="rgb"/>
            <string name="component_format" value="float32"/>
            <rfilter type="box"/>
        </film>
    </sensor>
    <emitter type="point">
        <point name="position" value="4, 0.8, 1.5"/>
        <spectrum name="intensity" value="360:30, 450:34, 550:40, 650:46, 750:50, 830:52"/>
    </emitter>
    <shape type="ply">
        <string name="filename" value="bumpy.ply"/>
        <bsdf type="roughconductor">
            <string name="material" value="Cu"/>
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.25"/>
        </bsdf>
    </shape>
    <shape type="rectangle">
        <transform name="to_world">
            <scale value="6"/>
            <rotate x="1" angle="-90"/>
            <translate y="-1.06"/>
        </transform>
        <bsdf type="diffuse">
            <float name="reflectance" value="0.5"/>
        </bsdf>
    </shape>
</scene>
"#;

/// Write `bumpy.ply` and `mesh.xml` into `dir`; the triangle count.
fn emit_mesh_scene(dir: &Path, level: u32) -> usize {
    std::fs::create_dir_all(dir).expect("create the scene folder");
    let n = write_ply(&dir.join("bumpy.ply"), level);
    std::fs::write(dir.join("mesh.xml"), MESH_XML).expect("write mesh.xml");
    n
}

fn load(path: &Path, size: u32, spp: Option<u32>) -> Scene {
    let mut sc = scene::load(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    sc.camera.width = size;
    sc.camera.height = size;
    if let Some(spp) = spp {
        sc.settings.spp = spp;
    }
    sc
}

/// One render: (seconds.render, worker CPU seconds, camera samples).
fn render_once(sc: &Scene, threads: usize) -> (f64, f64, u64) {
    let opts = RenderOptions { threads: Some(threads), ..Default::default() };
    let (p0, t0) = (process_cpu(), thread_cpu());
    let out = render::render(sc, &opts).expect("render");
    let cpu = (process_cpu() - p0) - (thread_cpu() - t0);
    (out.stats.seconds.render, cpu, out.stats.camera_rays)
}

fn render_rows(name: &str, sc: &Scene, runs: u32) {
    let mut wall1 = 0.0;
    for threads in [1usize, 2] {
        let (mut wall, mut cpu, mut n) = (Vec::new(), Vec::new(), 0);
        for _ in 0..runs {
            let (w, c, k) = render_once(sc, threads);
            wall.push(w);
            cpu.push(c);
            n = k;
        }
        let (w, c) = (median(wall), median(cpu));
        let eff = if threads == 1 {
            wall1 = w;
            "-".to_string()
        } else {
            format!("{:.0} %", 100.0 * wall1 / (threads as f64 * w))
        };
        println!(
            "| {name} | {}×{} | {} | {threads} | {w:.3} | {:.3} | {:.3} | {eff} |",
            sc.camera.width,
            sc.camera.height,
            sc.settings.spp,
            n as f64 / c / 1e6,
            n as f64 / w / threads as f64 / 1e6,
        );
    }
}

/// (Mrays per CPU-second, the checksum) of `f` over `n` rays: the median of `runs`.
fn ray_rate(n: usize, runs: u32, mut f: impl FnMut() -> usize) -> (f64, usize) {
    let (mut r, mut sum) = (Vec::new(), 0);
    for _ in 0..runs.max(1) {
        let t0 = thread_cpu();
        sum = f();
        r.push(n as f64 / (thread_cpu() - t0) / 1e6);
    }
    (median(r), sum)
}

struct Lcg(u64);
impl Lcg {
    fn f(&mut self) -> f32 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((self.0 >> 40) as f32) / (1u64 << 24) as f32
    }
}

/// A running FNV-1a hash of 32-bit words (the BVH rows' checksum of every hit's bits).
struct Fnv(u64);
impl Fnv {
    fn word(&mut self, w: u32) {
        for b in w.to_le_bytes() {
            self.0 = (self.0 ^ b as u64).wrapping_mul(0x100000001b3);
        }
    }
    fn vec3(&mut self, v: Vec3) {
        for x in v.to_array() {
            self.word(x.to_bits());
        }
    }
}

/// The hash of every closest hit's bits (object, primitive, t, point, normals, uv, barycentrics).
fn hits_hash(hits: &[Option<Hit>]) -> u64 {
    let mut h = Fnv(0xcbf29ce484222325);
    for hit in hits {
        let Some(x) = hit else {
            h.word(u32::MAX);
            continue;
        };
        h.word(x.object);
        h.word(x.primitive);
        h.word(x.t.to_bits());
        for v in [x.p, x.p_error, x.ng, x.ns, x.dpdu, x.bary] {
            h.vec3(v);
        }
        for u in x.uv.to_array() {
            h.word(u.to_bits());
        }
    }
    h.0
}

// One function per BVH row so that a profiler (`perf report`, `valgrind --tool=callgrind
// --toggle-collect='*camera_pass*'`) can tell them apart.
#[inline(never)]
fn camera_pass(world: &prism::geometry::World, rays: &[Ray]) -> usize {
    rays.iter().filter(|r| world.intersect(r).is_some()).count()
}

#[inline(never)]
fn camera_packet_pass(world: &prism::geometry::World, rays: &[Ray], out: &mut [Option<Hit>]) -> usize {
    let origin = world.shared_origin(rays[0].o);
    world.intersect_packet(rays, &origin, out);
    out.iter().filter(|h| h.is_some()).count()
}

#[inline(never)]
fn shadow_pass(world: &prism::geometry::World, hits: &[Hit], light: Vec3) -> usize {
    hits.iter().filter(|h| world.occluded(h, light)).count()
}

#[inline(never)]
fn shadow_packet_pass(world: &prism::geometry::World, hits: &[Hit], light: Vec3, out: &mut [bool]) -> usize {
    let all = world.occluders(None);
    let rays: Vec<Ray> = hits.iter().map(|h| h.spawn_ray_to(light)).collect();
    world.occluded_by_meshes(&rays, out);
    for (o, r) in out.iter_mut().zip(&rays) {
        *o = *o || world.occluded_by_shapes(r, &all);
    }
    out.iter().filter(|&&o| o).count()
}

#[inline(never)]
fn incoherent_pass(world: &prism::geometry::World, rays: &[Ray]) -> usize {
    rays.iter().filter(|r| world.intersect(r).is_some()).count()
}

fn bvh_rows(sc: &Scene, runs: u32) {
    let world = render::world::build(sc).expect("world");
    let cam = &sc.camera;
    let (w, h) = (cam.width, cam.height);
    let mut rays = Vec::with_capacity((w * h) as usize);
    for ty in (0..h).step_by(16) {
        for tx in (0..w).step_by(16) {
            for y in ty..(ty + 16).min(h) {
                for x in tx..(tx + 16).min(w) {
                    let (o, d) = cam.ray(x as f64 + 0.5, y as f64 + 0.5);
                    rays.push(Ray::new(o.as_vec3(), d.as_vec3()));
                }
            }
        }
    }
    let (cr, nh) = ray_rate(rays.len(), runs, || camera_pass(&world, &rays));
    let mut packed = vec![None; rays.len()];
    let (pr, np) = ray_rate(rays.len(), runs, || camera_packet_pass(&world, &rays, &mut packed));
    let cam_hits: Vec<Option<Hit>> = rays.iter().map(|r| world.intersect(r)).collect();
    assert_eq!(hits_hash(&packed), hits_hash(&cam_hits), "packets find the hits of single rays");
    let hits: Vec<Hit> = cam_hits.iter().flatten().copied().collect();
    let light = sc.lights[0].sample(DVec3::ZERO).p_light.expect("a point light").as_vec3();
    let (sr, occ) = ray_rate(hits.len(), runs, || shadow_pass(&world, &hits, light));
    // the same shadow rays in packets of consecutive camera hits (what the renderer's packets hold)
    let mut blocked = vec![false; hits.len()];
    let (spr, socc) = ray_rate(hits.len(), runs, || shadow_packet_pass(&world, &hits, light, &mut blocked));
    let single: Vec<bool> = hits.iter().map(|h| world.occluded(h, light)).collect();
    assert_eq!(blocked, single, "packets find the occluders of single rays");
    let mut rng = Lcg(3);
    let random: Vec<Ray> = (0..rays.len())
        .map(|_| {
            let o = Vec3::new(rng.f() - 0.5, rng.f() - 0.5, rng.f() - 0.5).normalize_or(Vec3::X) * 3.0;
            let t = Vec3::new(rng.f(), rng.f(), rng.f()) * 1.8 - 0.9;
            Ray::new(o, (t - o).normalize())
        })
        .collect();
    let (rr, nr) = ray_rate(random.len(), runs, || incoherent_pass(&world, &random));
    let pct = |a: usize, b: usize| 100.0 * a as f64 / b as f64;
    println!("| camera (closest hit, {:.1} % hit) | {} | {cr:.3} |", pct(nh, rays.len()), rays.len());
    println!(
        "| camera, {}-ray packets (closest hit, {:.1} % hit) | {} | {pr:.3} |",
        prism::geometry::PACKET,
        pct(np, rays.len()),
        rays.len()
    );
    println!("| shadow (any hit, {:.1} % occluded) | {} | {sr:.3} |", pct(occ, hits.len()), hits.len());
    println!(
        "| shadow, {}-ray packets (any hit, {:.1} % occluded) | {} | {spr:.3} |",
        prism::geometry::PACKET,
        pct(socc, hits.len()),
        hits.len()
    );
    println!("| incoherent (closest hit, {:.1} % hit) | {} | {rr:.3} |", pct(nr, random.len()), random.len());
    if args().iter().any(|a| a == "--bvh-hash") {
        // the bits of every hit and every shadow answer: equal before and after a BVH change
        let occluded: Vec<bool> = hits.iter().map(|h| world.occluded(h, light)).collect();
        let mut s = Fnv(0xcbf29ce484222325);
        occluded.iter().for_each(|&o| s.word(o as u32));
        let incoherent: Vec<Option<Hit>> = random.iter().map(|r| world.intersect(r)).collect();
        println!();
        println!(
            "hashes: camera {:016x} shadow {:016x} incoherent {:016x}",
            hits_hash(&cam_hits),
            s.0,
            hits_hash(&incoherent)
        );
    }
}

fn main() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let level = arg_u32("--level", 8);
    if let Some(dir) = arg("--emit") {
        let n = emit_mesh_scene(Path::new(&dir), level);
        println!("wrote {dir}/mesh.xml and {dir}/bumpy.ply ({n} triangles)");
        return;
    }
    let size = arg_u32("--size", 256);
    let runs = arg_u32("--runs", 3).max(1);
    let spp = arg("--spp").and_then(|v| v.parse().ok());
    let only = arg("--only");
    let wanted = |n: &str| only.as_deref().is_none_or(|o| o.split(',').any(|x| x == n));
    let tmp = std::env::temp_dir().join(format!("prism-throughput-{}", std::process::id()));
    let load_avg = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!("prism throughput, {size}² px, median of {runs}; load average at start: {}", load_avg.trim());
    println!();
    println!(
        "| scene | pixels | spp | threads | render s | Msamples per CPU-s | Msamples/s per thread | 2-thread efficiency |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let mut mesh_scene = None;
    let scenes = [
        ("copper", root.join("tests/fixtures/mitsuba/rgb_copper.toml")),
        ("plastic-copper", root.join("tools/bench/scenes/plastic_copper.xml")),
        ("default", root.join("scenes/default.toml")),
        ("mesh", tmp.join("mesh.xml")),
    ];
    for (name, path) in scenes {
        let needed = wanted(name) || (name == "mesh" && wanted("bvh"));
        if !needed {
            continue;
        }
        if name == "mesh" {
            emit_mesh_scene(&tmp, level);
        }
        let sc = load(&path, size, spp);
        if wanted(name) {
            render_rows(name, &sc, runs);
        }
        if name == "mesh" {
            mesh_scene = Some(sc);
        }
    }
    if let Some(sc) = mesh_scene.filter(|_| wanted("bvh")) {
        println!();
        println!("BVH, mesh scene ({level}-level icosphere + floor), 1 thread, median of {runs}:");
        println!();
        println!("| rays | count | Mrays per CPU-s |");
        println!("|---|---|---|");
        bvh_rows(&sc, runs);
    }
    let _ = std::fs::remove_dir_all(&tmp);
    let load_avg = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!();
    println!("load average at end: {}", load_avg.trim());
}
