//! Changes after upload: moved or relinked instances, a new top level, a
//! new output size. Each rewrites only the buffers that changed and
//! rebinds only when one had to grow.

use accel::FlatScene;
use accel::layout::Link;
use bytemuck::Zeroable;

use super::Renderer;
use super::buffers::{
    check_depth, check_size, instance_bytes, node_bytes, padded_bytes, tlas_bytes, tlas_capacity,
};
use super::output::Output;
use super::readback::scoped;
use crate::error::GpuError;

impl Renderer {
    /// Rewrites the instance array (after `SceneAccel::move_instance`,
    /// together with [`Renderer::update_tlas`]).
    pub fn update_instances(&mut self, scene: &FlatScene) -> Result<(), GpuError> {
        let grew = scoped(&self.ctx, "updating instances", || {
            let bytes = instance_bytes(scene, self.scene.tlas_capacity);
            self.scene
                .instances
                .rewrite(&self.ctx.device, &self.ctx.queue, &bytes)
        })??;
        self.records_rewritten(scene, grew);
        Ok(())
    }

    /// Rewrites the link array and the instances (whose link indices
    /// changed) after `SceneAccel::relink`. The pipeline is kept unless the
    /// new links need a feature it was built without.
    pub fn update_links(&mut self, scene: &FlatScene) -> Result<(), GpuError> {
        let links = padded_bytes(&scene.links, Link::zeroed());
        let grew = scoped(&self.ctx, "updating links", || {
            let (device, queue) = (&self.ctx.device, &self.ctx.queue);
            let a = self.scene.links.rewrite(device, queue, &links)?;
            let bytes = instance_bytes(scene, self.scene.tlas_capacity);
            let b = self.scene.instances.rewrite(device, queue, &bytes)?;
            Ok::<_, GpuError>(a || b)
        })??;
        self.records_rewritten(scene, grew);
        Ok(())
    }

    /// After the instance records (and maybe the links) were rewritten:
    /// rebinds if an array grew, and follows what the records now need.
    fn records_rewritten(&mut self, scene: &FlatScene, grew: bool) {
        if grew {
            self.rebind();
        }
        // An edit may have made an instance a mirror, or moved a portal.
        self.scene.needs = self.scene.needs.with_records_of(scene);
        self.scene.light_links = accel::LightLinks::of(scene);
    }

    /// Rewrites the top-level nodes: in place while they fit the slots
    /// reserved for them, else the whole node array with more slots (and
    /// the instances, whose bottom-level roots move with it).
    pub fn update_tlas(&mut self, scene: &FlatScene) -> Result<(), GpuError> {
        check_depth(scene)?;
        let len = scene.tlas_nodes.len();
        let grew = scoped(&self.ctx, "updating the top level", || {
            if len <= self.scene.tlas_capacity as usize {
                let top = tlas_bytes(&scene.tlas_nodes);
                return self
                    .scene
                    .nodes
                    .rewrite(&self.ctx.device, &self.ctx.queue, &top);
            }
            let capacity = tlas_capacity(len);
            let bytes = node_bytes(scene, capacity);
            let a = self
                .scene
                .nodes
                .rewrite(&self.ctx.device, &self.ctx.queue, &bytes)?;
            let bytes = instance_bytes(scene, capacity);
            let b = self
                .scene
                .instances
                .rewrite(&self.ctx.device, &self.ctx.queue, &bytes)?;
            self.scene.tlas_capacity = capacity;
            Ok::<_, GpuError>(a || b)
        })??;
        if grew {
            self.rebind();
        }
        Ok(())
    }

    /// Everything `SceneAccel::move_instance`, `relink` or `set_origin` can
    /// change: instances, links and the top level. Bottom levels stay.
    pub fn update_dynamic(&mut self, scene: &FlatScene) -> Result<(), GpuError> {
        self.update_links(scene)?;
        self.update_tlas(scene)
    }

    /// Rewrites only the arrays `dirty` names (what a `world::World` edit
    /// or change of origin reports). Bottom levels and the pipeline stay,
    /// unless new links need a feature it was built without.
    pub fn update(&mut self, scene: &FlatScene, dirty: accel::Dirty) -> Result<(), GpuError> {
        if dirty.links {
            // Rewrites the instances too: their link indices live there.
            self.update_links(scene)?;
        } else if dirty.instances {
            self.update_instances(scene)?;
        }
        if dirty.tlas {
            self.update_tlas(scene)?;
        }
        Ok(())
    }

    /// Recreates the output texture at a new size (no-op if unchanged).
    pub fn resize(&mut self, width: u32, height: u32) -> Result<(), GpuError> {
        if (width, height) == self.size() {
            return Ok(());
        }
        check_size(&self.ctx.device.limits(), width, height)?;
        let device = &self.ctx.device;
        self.output = scoped(&self.ctx, "resizing the output", || {
            Output::new(device, width, height)
        })?;
        self.output_generation += 1;
        self.rebind();
        Ok(())
    }
}
