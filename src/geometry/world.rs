//! The scene's geometry as one queryable aggregate.
//!
//! [`World::intersect`] finds the closest hit over every object; [`World::occluded`] and
//! [`World::occluded_dir`] answer shadow queries toward a point or along a direction, starting
//! from a [`Hit`] with pbrt-v4's error-bound offset (no epsilon to tune). Analytic shapes are
//! tested one by one (scenes have a handful); all mesh triangles share one BVH, built only when
//! the scene has meshes. All queries take `&self`, allocate nothing and may run on many threads.

use glam::{DVec3, Vec2, Vec3};

use super::bound::Pretest;
use super::bvh::{BvhHit, MeshBvh, PACKET};
use super::hit::{Hit, HitNeeds};
use super::mesh::{TriangleMesh, face_normal};
use super::packet;
use super::ray::Ray;
use super::shape::AnalyticShape;
use super::triangle::hit_point;

/// A ray origin with its object-space image under each analytic shape of a [`World`]
/// ([`World::shared_origin`]).
#[derive(Clone, Debug, Default)]
pub struct SharedOrigin {
    o: Vec3,
    objects: Vec<DVec3>,
}

/// The objects one kind of shadow query is tested against ([`World::occluders`]): analytic
/// shapes by their slot, and the BVH or not.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Occluders {
    analytic: Vec<u32>,
    bvh: bool,
    left_out: u32,
}

impl Occluders {
    /// Analytic shapes a query against this set does not test.
    pub fn left_out(&self) -> u32 {
        self.left_out
    }

    /// Whether a query against this set goes through the BVH (the world has meshes and the
    /// set lists one).
    pub fn meshes(&self) -> bool {
        self.bvh
    }
}

/// One object of the scene.
#[derive(Clone, Debug)]
#[non_exhaustive]
pub enum Shape {
    /// An analytic surface.
    Analytic(AnalyticShape),
    /// A triangle mesh.
    Mesh(TriangleMesh),
}

impl From<AnalyticShape> for Shape {
    fn from(s: AnalyticShape) -> Self {
        Shape::Analytic(s)
    }
}

impl From<TriangleMesh> for Shape {
    fn from(m: TriangleMesh) -> Self {
        Shape::Mesh(m)
    }
}

/// What building the world did (for `--stats`, conventions §6).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WorldStats {
    /// True when the scene has meshes and a BVH was built over them.
    pub bvh_built: bool,
    /// Seconds spent building the BVH (0 when none was built): `seconds.bvh`.
    pub bvh_seconds: f64,
    /// Triangles in the BVH (after degenerate ones were skipped).
    pub triangles: usize,
    /// Mesh triangles skipped at load: zero area, a non-finite vertex, a NaN or zero normal.
    pub degenerate_primitives_skipped: usize,
    /// Of those, the triangles dropped for a zero or NaN vertex normal.
    pub bad_normal_primitives_skipped: usize,
}

/// All objects of a scene. Object `i` is `shapes[i]` as given to [`World::new`].
#[derive(Clone, Debug, Default)]
pub struct World {
    shapes: Vec<Shape>,
    analytic: Vec<(u32, AnalyticShape)>,
    bvh: Option<MeshBvh>,
    stats: WorldStats,
    needs: HitNeeds,
}

impl World {
    /// Gather the objects; builds the BVH when there is at least one mesh triangle.
    pub fn new(shapes: Vec<Shape>) -> World {
        let mut analytic = Vec::new();
        let mut meshes = Vec::new();
        let mut stats = WorldStats::default();
        for (i, s) in shapes.iter().enumerate() {
            match s {
                Shape::Analytic(a) => analytic.push((i as u32, *a)),
                Shape::Mesh(m) => {
                    stats.degenerate_primitives_skipped += m.degenerate_skipped;
                    stats.bad_normal_primitives_skipped += m.bad_normals_skipped;
                    if !m.indices.is_empty() {
                        meshes.push((i as u32, m));
                    }
                }
            }
        }
        let bvh = (!meshes.is_empty()).then(|| {
            let (bvh, took) = MeshBvh::build(&meshes);
            stats.bvh_built = true;
            stats.bvh_seconds = took.as_secs_f64();
            stats.triangles = bvh.triangle_count();
            bvh
        });
        World { shapes, analytic, bvh, stats, needs: HitNeeds::ALL }
    }

    /// The shadow-ray origin of [`super::hanika_shadow_origin`] for a hit on a mesh with vertex
    /// normals (oriented to the side of the hit's shading normal); None for analytic shapes and
    /// meshes without normals.
    pub fn terminator_origin(&self, hit: &Hit) -> Option<Vec3> {
        let Shape::Mesh(m) = self.shapes.get(hit.object as usize)? else { return None };
        let normals = m.normals.as_ref()?;
        let idx = m.indices.get(hit.primitive as usize)?;
        let mut n = idx.map(|i| normals[i as usize]);
        let interpolated = hit.bary.x * n[0] + hit.bary.y * n[1] + hit.bary.z * n[2];
        if interpolated.dot(hit.ns) < 0.0 {
            n = n.map(|v| -v);
        }
        Some(super::hanika_shadow_origin(idx.map(|i| m.positions[i as usize]), n, hit.bary))
    }

    /// The shapes, in the order they were given.
    pub fn shapes(&self) -> &[Shape] {
        &self.shapes
    }

    /// The mesh of object `object`, if it is one (for vertex lookups: `indices[hit.primitive]`).
    pub fn mesh(&self, object: u32) -> Option<&TriangleMesh> {
        match self.shapes.get(object as usize) {
            Some(Shape::Mesh(m)) => Some(m),
            _ => None,
        }
    }

    /// Compute only these parts of the hit records [`World::intersect`] returns (the render
    /// plan's `hit_needs`; [`HitNeeds::ALL`] until set).
    pub fn set_hit_needs(&mut self, needs: HitNeeds) {
        self.needs = needs;
    }

    /// Build statistics (BVH, degenerate triangles).
    pub fn stats(&self) -> &WorldStats {
        &self.stats
    }

    /// The closest hit with `ray.t_min < t < ray.t_max`, or `None` (also for an invalid ray).
    pub fn intersect(&self, ray: &Ray) -> Option<Hit> {
        self.intersect_origins(ray, None)
    }

    /// The object-space image of the ray origin `o` under every analytic shape, for
    /// [`World::intersect_from`]: a pinhole camera's rays share it.
    pub fn shared_origin(&self, o: Vec3) -> SharedOrigin {
        SharedOrigin { o, objects: self.analytic.iter().map(|(_, s)| s.object_origin(o)).collect() }
    }

    /// [`World::intersect`] (the same bits) of a ray that may start at `origin.o`: then the
    /// shapes' object-space origins come from `origin` instead of being transformed again.
    pub fn intersect_from(&self, ray: &Ray, origin: &SharedOrigin) -> Option<Hit> {
        let shared = (ray.o == origin.o && origin.objects.len() == self.analytic.len())
            .then_some(origin.objects.as_slice());
        self.intersect_origins(ray, shared)
    }

    /// [`World::intersect_from`] of each ray (`out[i]` for `rays[i]`, as many as both slices
    /// have; the same bits), [`packet::LANES`] rays at a time: where every ray of a packet is
    /// valid and starts at `origin.o`, the analytic shapes are solved for all of them at once,
    /// one ray per SIMD lane ([`packet`]), and only the closest hit of each builds its record,
    /// the lanes' analytic records together (`packet::records`); otherwise ray by ray.
    pub fn intersect_packet(&self, rays: &[Ray], origin: &SharedOrigin, out: &mut [Option<Hit>]) {
        if rays.len() > packet::LANES || out.len() > packet::LANES {
            for (r, o) in rays.chunks(packet::LANES).zip(out.chunks_mut(packet::LANES)) {
                self.intersect_packet(r, origin, o);
            }
            return;
        }
        let n = rays.len().min(out.len());
        let (rays, out) = (&rays[..n], &mut out[..n]);
        let shared = origin.objects.len() == self.analytic.len()
            && rays.iter().all(|r| r.o == origin.o && r.is_valid());
        if !shared || rays.is_empty() {
            for (o, r) in out.iter_mut().zip(rays) {
                *o = self.intersect_from(r, origin);
            }
            return;
        }
        // idle lanes repeat the last ray; their answers are dropped
        let lane = |i: usize| &rays[i.min(rays.len() - 1)];
        let q = packet::Query {
            shapes: &self.analytic,
            origins: &origin.objects,
            d: std::array::from_fn(|i| lane(i).d.to_array()),
            t_min: std::array::from_fn(|i| lane(i).t_min),
        };
        let mut t_max = std::array::from_fn(|i| lane(i).t_max);
        let best = packet::closest(&q, &mut t_max);
        // a camera packet is one BVH packet
        const _: () = assert!(packet::LANES <= PACKET);
        let mut meshes = [None; packet::LANES];
        if let Some(bvh) = &self.bvh {
            bvh.intersect_packet(rays, &t_max, &mut meshes);
        }
        // the analytic records of the lanes no mesh triangle is nearer for, built together
        let mesh_nearer = |i: usize| self.nearer_mesh(&meshes[i], best[i].map(|b| b.0)).is_some();
        let pick = std::array::from_fn(|i| i < n && best[i].is_some() && !mesh_nearer(i));
        for (i, o) in out.iter_mut().enumerate() {
            if !pick[i] {
                // a miss written as such: copying closest_of's whole answer out of the stack
                // would wait on stores of other widths there (docs/throughput.md item 12)
                *o = meshes[i].and_then(|m| self.closest_of(Some(m), None));
            }
        }
        let picked = packet::Picked {
            shapes: &self.analytic,
            origins: &origin.objects,
            best: &best,
            pick,
            needs: self.needs,
        };
        packet::records(&picked, out);
    }

    /// [`World::intersect`] with the analytic shapes' object-space origins given, if known.
    fn intersect_origins(&self, ray: &Ray, origins: Option<&[DVec3]>) -> Option<Hit> {
        if !ray.is_valid() {
            return None;
        }
        let mut best: Option<(f64, usize, DVec3, DVec3)> = None;
        let mut t_max = ray.t_max;
        let d32 = ray.d.as_dvec3();
        for (k, (_, s)) in self.analytic.iter().enumerate() {
            // a shape whose bound the ray misses has no root: best and t_max stay as they are
            let pre = s.pretest(ray);
            if pre == Pretest::Missed {
                continue;
            }
            let o = match origins {
                Some(os) => os[k],
                None => s.object_origin(ray.o),
            };
            let d = s.to_world().inverse_matrix().transform_vector3(d32);
            if let Some(t) = s.intersect_object_after(pre, o, d, ray.t_min, t_max)
                && best.is_none_or(|(bt, ..)| t < bt)
            {
                best = Some((t, k, o, d));
                // Keep the f64 root exact for the final hit; shrink the range conservatively.
                t_max = (t as f32).next_up().min(t_max);
            }
        }
        self.closest_hit(ray, t_max, best)
    }

    /// The closest hit given the analytic shapes' closest root (`(t, shape, object-space o, d)`)
    /// and the range it left (`t_max`): a nearer mesh triangle's, or that root's record.
    #[inline(always)]
    fn closest_hit(&self, ray: &Ray, t_max: f32, best: Option<(f64, usize, DVec3, DVec3)>) -> Option<Hit> {
        self.closest_of(self.bvh.as_ref().and_then(|b| b.intersect(ray, t_max)), best)
    }

    /// The mesh of the BVH's closest hit `mesh` when [`World::closest_of`] takes that hit over
    /// the analytic root at `best_t`.
    #[inline(always)]
    fn nearer_mesh(&self, mesh: &Option<BvhHit>, best_t: Option<f64>) -> Option<&TriangleMesh> {
        let bh = mesh.as_ref().filter(|bh| best_t.is_none_or(|bt| (bh.hit.t as f64) < bt))?;
        match self.shapes.get(bh.slot.object as usize) {
            Some(Shape::Mesh(m)) => Some(m),
            _ => None,
        }
    }

    /// [`World::closest_hit`] given the BVH's closest hit in that range.
    #[inline(always)]
    fn closest_of(&self, mesh: Option<BvhHit>, best: Option<(f64, usize, DVec3, DVec3)>) -> Option<Hit> {
        if let Some(m) = self.nearer_mesh(&mesh, best.map(|b| b.0))
            && let Some(bh) = &mesh
        {
            return Some(mesh_hit(m, bh));
        }
        let (t, k, o, d) = best?;
        let (obj, s) = &self.analytic[k];
        Some(s.hit_object(o, d, t, *obj, self.needs))
    }

    /// True when anything blocks `ray` for `t_min < t < t_max`.
    pub fn occluded_ray(&self, ray: &Ray) -> bool {
        if !ray.is_valid() {
            return false;
        }
        self.analytic.iter().any(|(_, s)| s.intersect_t(ray).is_some())
            || self.bvh.as_ref().is_some_and(|b| b.occluded(ray))
    }

    /// The shadow-query set of `objects` (`None`: every object): its analytic shapes, and the
    /// BVH when one of them is a mesh (the BVH is tested whole).
    pub fn occluders(&self, objects: Option<&[u32]>) -> Occluders {
        let Some(objects) = objects else {
            let analytic = (0..self.analytic.len() as u32).collect();
            return Occluders { analytic, bvh: self.bvh.is_some(), left_out: 0 };
        };
        // the analytic slots are in object order: each listed object's is found by bisection
        let slot = |o: u32| self.analytic.binary_search_by_key(&o, |(obj, _)| *obj).ok();
        let analytic: Vec<u32> = objects.iter().filter_map(|&o| slot(o)).map(|k| k as u32).collect();
        let mesh = |o: u32| matches!(self.shapes.get(o as usize), Some(Shape::Mesh(_)));
        let bvh = self.bvh.is_some() && objects.iter().any(|&o| mesh(o));
        let left_out = (self.analytic.len() - analytic.len()) as u32;
        Occluders { analytic, bvh, left_out }
    }

    /// [`World::occluded_ray`] tested against the set `among` alone: the same answer whenever
    /// the objects left out cannot block `ray` (what `plan::shadows` proves of its lists).
    ///
    /// Always inlined, with the shape test: a shadow ray made just before would otherwise go
    /// through the stack, where the test's 16-byte load of `d.y, d.z, t_min, t_max` would wait on
    /// the maker's narrower stores (no store-to-load forwarding; docs/throughput.md item 12).
    #[inline(always)]
    pub fn occluded_among(&self, ray: &Ray, among: &Occluders) -> bool {
        if !ray.is_valid() {
            return false;
        }
        among.analytic.iter().any(|&k| self.analytic[k as usize].1.intersect_t_inlined(ray).is_some())
            || (among.bvh && self.bvh.as_ref().is_some_and(|b| b.occluded(ray)))
    }

    /// The analytic part of [`World::occluded_among`]: whether a shape of `among` blocks `ray`.
    #[inline(always)]
    pub fn occluded_by_shapes(&self, ray: &Ray, among: &Occluders) -> bool {
        ray.is_valid()
            && among.analytic.iter().any(|&k| self.analytic[k as usize].1.intersect_t_inlined(ray).is_some())
    }

    /// The mesh part of [`World::occluded_among`] for each of `rays` (`out[i]`: whether a
    /// triangle blocks `rays[i]`, which must be valid), [`PACKET`] rays at a time through the
    /// BVH, each answer its own traversal's.
    pub fn occluded_by_meshes(&self, rays: &[Ray], out: &mut [bool]) {
        let Some(bvh) = &self.bvh else {
            out.fill(false);
            return;
        };
        for (r, o) in rays.chunks(PACKET).zip(out.chunks_mut(PACKET)) {
            bvh.occluded_packet(r, o);
        }
    }

    /// Shadow query toward the point `to` (a point light): true when something lies strictly
    /// between the offset origin at `from` and `to` (up to `1 − SHADOW_EPSILON` of the way).
    pub fn occluded(&self, from: &Hit, to: Vec3) -> bool {
        self.occluded_ray(&from.spawn_ray_to(to))
    }

    /// Shadow query along `dir` (toward a directional light), to infinity.
    pub fn occluded_dir(&self, from: &Hit, dir: Vec3) -> bool {
        self.occluded_ray(&from.spawn_ray(dir))
    }
}

/// The hit record on a triangle of mesh `m`.
fn mesh_hit(m: &TriangleMesh, bh: &BvhHit) -> Hit {
    let (idx, th) = (bh.slot.vertices, &bh.hit);
    let v = bh.positions.map(Vec3::from);
    let b = th.b;
    let (p, p_error) = hit_point(&v, b);
    let ng = face_normal(v[0], v[1], v[2]).unwrap_or(Vec3::Z);
    let ns = match &m.normals {
        Some(ns) => {
            let n = ns[idx[0] as usize] * b[0] + ns[idx[1] as usize] * b[1] + ns[idx[2] as usize] * b[2];
            n.try_normalize().unwrap_or(ng)
        }
        None => ng,
    };
    let (dp1, dp2) = (v[1] - v[0], v[2] - v[0]);
    let (uv, dpdu) = match &m.uvs {
        Some(uvs) => {
            let t = idx.map(|i| uvs[i as usize]);
            let uv = t[0] * b[0] + t[1] * b[1] + t[2] * b[2];
            // dp/du from the uv parameterisation (Mitsuba's mesh): solve the 2×2 system
            let (d1, d2) = (t[1] - t[0], t[2] - t[0]);
            let det = d1.x * d2.y - d1.y * d2.x;
            let dpdu = if det != 0.0 && det.is_finite() { (dp1 * d2.y - dp2 * d1.y) / det } else { dp1 };
            (uv, if dpdu.is_finite() { dpdu } else { dp1 })
        }
        None => (Vec2::new(b[1], b[2]), dp1),
    };
    let (object, primitive) = (bh.slot.object, bh.slot.primitive);
    Hit { t: th.t, p, p_error, ng, ns, uv, dpdu, object, primitive, bary: Vec3::from(b) }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A packet's hits are `intersect_from`'s, ray by ray (every field equal; a hit's fields
    /// are never NaN): spheres, a rectangle, a disk and a plane with a mesh in front of some of
    /// them, packets of 1 to 8 rays, rays from the shared origin and from elsewhere (the
    /// ray-by-ray fallback), an invalid ray among them, `t_min` below 0 and finite `t_max`.
    #[test]
    fn a_packet_has_the_bits_of_intersect_from_per_ray() {
        use crate::geometry::shape::ShapeKind;
        use crate::geometry::transform::Transform;
        let shapes: Vec<Shape> = vec![
            AnalyticShape::sphere(Vec3::new(-1.2, 0.0, 0.0), 1.0).unwrap().into(),
            AnalyticShape::sphere(Vec3::new(1.1, 0.3, -0.5), 0.7).unwrap().into(),
            AnalyticShape::plane(Vec3::new(0.0, -1.0, 0.0), Vec3::Y).unwrap().into(),
            AnalyticShape::transformed(
                ShapeKind::Rectangle,
                Transform::scale(DVec3::splat(2.0))
                    .unwrap()
                    .then(&Transform::translate(DVec3::new(0.0, 0.5, -3.0)).unwrap()),
            )
            .into(),
            AnalyticShape::transformed(
                ShapeKind::Disk,
                Transform::translate(DVec3::new(-1.5, 1.0, -1.0)).unwrap(),
            )
            .into(),
            super::super::uv_sphere(Vec3::new(0.2, 0.4, 1.5), 0.5, 12).into(),
        ];
        let world = World::new(shapes);
        let eye = Vec3::new(0.1, 2.5, 6.0);
        let shared = world.shared_origin(eye);
        let (mut hits, mut objects) = (0, [0u32; 6]);
        for i in 0..2048usize {
            let n = 1 + i % 4;
            let rays: Vec<Ray> = (0..n)
                .map(|j| {
                    let k = (4 * i + j) as f32;
                    let (x, y) = ((k % 64.0) / 32.0 - 1.0, (k / 64.0).floor() / 64.0 - 1.0);
                    let o = if i % 17 == 0 && j == 1 { Vec3::new(-3.0, 1.0, 4.0) } else { eye };
                    let d = if i % 29 == 0 && j == 0 { Vec3::ZERO } else { Vec3::new(x, y - 0.4, -1.0) };
                    // some rays start behind the eye, some stop short
                    let t_min = if i % 5 == 1 { -2.0 } else { 0.0 };
                    let t_max = if i % 7 == 3 { 6.5 } else { f32::INFINITY };
                    Ray { o, d, t_min, t_max }
                })
                .collect();
            let mut out = vec![None; n];
            world.intersect_packet(&rays, &shared, &mut out);
            // longer slices go `LANES` at a time, a shorter `out` takes its share
            let mut twice = vec![None; 2 * n];
            world.intersect_packet(&[rays.clone(), rays.clone()].concat(), &shared, &mut twice);
            assert_eq!(twice[..n], out[..]);
            assert_eq!(twice[n..], out[..]);
            for (r, got) in rays.iter().zip(&out) {
                let want = world.intersect_from(r, &shared);
                // as text, so that −0 and +0 differ
                assert_eq!(format!("{got:?}"), format!("{want:?}"), "packet {i}, ray {r:?}");
                if let Some(h) = want {
                    hits += 1;
                    objects[h.object as usize] += 1;
                }
            }
        }
        assert!(hits > 2000 && objects.iter().all(|&k| k > 20), "{hits} hits, per object {objects:?}");
    }

    #[test]
    fn intersect_from_a_shared_origin_has_the_bits_of_intersect() {
        let shapes: Vec<Shape> = vec![
            AnalyticShape::sphere(Vec3::new(-1.2, 0.0, 0.0), 1.0).unwrap().into(),
            AnalyticShape::sphere(Vec3::new(1.1, 0.3, -0.5), 0.7).unwrap().into(),
            AnalyticShape::plane(Vec3::new(0.0, -1.0, 0.0), Vec3::Y).unwrap().into(),
        ];
        let world = World::new(shapes);
        let eye = Vec3::new(0.1, 2.5, 6.0);
        let shared = world.shared_origin(eye);
        let elsewhere = Vec3::new(-3.0, 1.0, 4.0);
        let mut objects_hit = [0; 3];
        for i in 0..4096 {
            let (x, y) = ((i % 64) as f32 / 32.0 - 1.0, (i / 64) as f32 / 32.0 - 1.0);
            let d = Vec3::new(x, y - 0.4, -1.0).normalize();
            for o in [eye, elsewhere] {
                let ray = Ray::new(o, d);
                let (a, b) = (world.intersect(&ray), world.intersect_from(&ray, &shared));
                assert_eq!(a, b, "ray {i} from {o}");
                if let Some(h) = a {
                    objects_hit[h.object as usize] += 1;
                }
            }
        }
        assert!(objects_hit.iter().all(|&n| n > 100), "{objects_hit:?}");
    }
}
