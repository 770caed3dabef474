//! Embree 3 (Debian's libembree-dev through the `embree` crate's raw
//! bindings) over the view's world-space triangles: one `rtcIntersect1` per
//! ray, and ray streams (`rtcIntersect1M`, one tile of rays per call).

use embree::sys;
use trace::Ray;

pub struct EmbreeAnchor {
    device: sys::RTCDevice,
    scene: sys::RTCScene,
}

// Embree's committed scenes may be traversed from any thread at once.
unsafe impl Send for EmbreeAnchor {}
unsafe impl Sync for EmbreeAnchor {}

impl EmbreeAnchor {
    pub fn new(world: &[[glam::Vec3; 3]]) -> EmbreeAnchor {
        // SAFETY: plain Embree 3 API use; every buffer is written within the
        // item counts it was created with.
        unsafe {
            let device = sys::rtcNewDevice(std::ptr::null());
            assert!(!device.is_null(), "rtcNewDevice failed");
            let scene = sys::rtcNewScene(device);
            let geometry = sys::rtcNewGeometry(device, sys::RTCGeometryType::TRIANGLE);
            let n = world.len();
            let vertices = sys::rtcSetNewGeometryBuffer(
                geometry,
                sys::RTCBufferType::VERTEX,
                0,
                sys::RTCFormat::FLOAT3,
                12,
                3 * n,
            ) as *mut f32;
            let indices = sys::rtcSetNewGeometryBuffer(
                geometry,
                sys::RTCBufferType::INDEX,
                0,
                sys::RTCFormat::UINT3,
                12,
                n,
            ) as *mut u32;
            assert!(!vertices.is_null() && !indices.is_null(), "Embree buffers");
            for (i, t) in world.iter().enumerate() {
                for (k, v) in t.iter().enumerate() {
                    let at = (3 * i + k) * 3;
                    *vertices.add(at) = v.x;
                    *vertices.add(at + 1) = v.y;
                    *vertices.add(at + 2) = v.z;
                    *indices.add(3 * i + k) = (3 * i + k) as u32;
                }
            }
            sys::rtcCommitGeometry(geometry);
            sys::rtcAttachGeometry(scene, geometry);
            sys::rtcReleaseGeometry(geometry);
            sys::rtcCommitScene(scene);
            EmbreeAnchor { device, scene }
        }
    }

    /// Embree's version as `major.minor.patch`.
    pub fn version(&self) -> String {
        // SAFETY: a live device.
        let v = unsafe { sys::rtcGetDeviceProperty(self.device, sys::RTCDeviceProperty::VERSION) };
        format!("{}.{}.{}", v / 10000, v / 100 % 100, v % 100)
    }

    fn ray_hit(r: &Ray) -> sys::RTCRayHit {
        embree::RayHit::new(sys::RTCRay {
            org_x: r.origin.x,
            org_y: r.origin.y,
            org_z: r.origin.z,
            tnear: r.t_min,
            dir_x: r.dir.x,
            dir_y: r.dir.y,
            dir_z: r.dir.z,
            time: 0.0,
            tfar: r.t_max,
            mask: u32::MAX,
            id: 0,
            flags: 0,
        })
    }

    /// `rtcIntersect1` per ray; hits among `rays`.
    pub fn trace_single(&self, rays: &[Ray]) -> usize {
        let mut context = embree::IntersectContext::coherent();
        rays.iter()
            .filter(|r| {
                let mut rh = Self::ray_hit(r);
                // SAFETY: a committed scene and a valid ray.
                unsafe { sys::rtcIntersect1(self.scene, &mut context, &mut rh) };
                rh.hit.geomID != u32::MAX
            })
            .count()
    }

    /// One `rtcIntersect1M` stream over all of `rays`.
    pub fn trace_stream(&self, rays: &[Ray]) -> usize {
        let mut context = embree::IntersectContext::coherent();
        let mut stream: Vec<sys::RTCRayHit> = rays.iter().map(Self::ray_hit).collect();
        // SAFETY: `stream` holds `rays.len()` packed ray-hits.
        unsafe {
            sys::rtcIntersect1M(
                self.scene,
                &mut context,
                stream.as_mut_ptr(),
                stream.len() as u32,
                std::mem::size_of::<sys::RTCRayHit>(),
            )
        };
        stream.iter().filter(|rh| rh.hit.geomID != u32::MAX).count()
    }
}

impl Drop for EmbreeAnchor {
    fn drop(&mut self) {
        // SAFETY: handles created in `new`, released once.
        unsafe {
            sys::rtcReleaseScene(self.scene);
            sys::rtcReleaseDevice(self.device);
        }
    }
}
