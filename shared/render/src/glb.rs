//! Binary glTF (`.glb`) of triangle meshes, one scene node per mesh, through the gltf
//! crate's JSON types and GLB writer.

use crate::png::RenderError;
use gltf::json;
use gltf::json::validation::Checked::Valid;
use gltf::json::validation::USize64;
use std::borrow::Cow;
use std::collections::BTreeMap;

/// Meshes collected for one `.glb`.
#[derive(Debug, Default)]
pub(crate) struct GlbBuilder {
    root: json::Root,
    bin: Vec<u8>,
    nodes: Vec<json::Index<json::Node>>,
}

impl GlbBuilder {
    fn view(
        &mut self,
        bytes: &[u8],
        target: json::buffer::Target,
    ) -> json::Index<json::buffer::View> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(bytes.len()),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: Some(Valid(target)),
            extensions: Default::default(),
            extras: Default::default(),
        })
    }

    fn accessor(
        &mut self,
        view: json::Index<json::buffer::View>,
        count: usize,
        kind: json::accessor::ComponentType,
        ty: json::accessor::Type,
        bounds: Option<([f32; 3], [f32; 3])>,
    ) -> json::Index<json::Accessor> {
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: Some(USize64(0)),
            count: USize64::from(count),
            component_type: Valid(json::accessor::GenericComponentType(kind)),
            type_: Valid(ty),
            min: bounds.map(|b| json::Value::from(b.0.to_vec())),
            max: bounds.map(|b| json::Value::from(b.1.to_vec())),
            name: None,
            normalized: false,
            sparse: None,
            extensions: Default::default(),
            extras: Default::default(),
        })
    }

    /// Adds a mesh of `verts` and triangles `tris` (indices into `verts`) as a node.
    pub fn mesh(&mut self, name: &str, verts: &[[f32; 3]], tris: &[u32]) {
        let (lo, hi) = verts
            .iter()
            .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), v| {
                (
                    [lo[0].min(v[0]), lo[1].min(v[1]), lo[2].min(v[2])],
                    [hi[0].max(v[0]), hi[1].max(v[1]), hi[2].max(v[2])],
                )
            });
        let vbytes: Vec<u8> = verts
            .iter()
            .flatten()
            .flat_map(|f| f.to_le_bytes())
            .collect();
        let ibytes: Vec<u8> = tris.iter().flat_map(|i| i.to_le_bytes()).collect();
        let pv = self.view(&vbytes, json::buffer::Target::ArrayBuffer);
        let iv = self.view(&ibytes, json::buffer::Target::ElementArrayBuffer);
        let positions = self.accessor(
            pv,
            verts.len(),
            json::accessor::ComponentType::F32,
            json::accessor::Type::Vec3,
            Some((lo, hi)),
        );
        let indices = self.accessor(
            iv,
            tris.len(),
            json::accessor::ComponentType::U32,
            json::accessor::Type::Scalar,
            None,
        );
        let primitive = json::mesh::Primitive {
            attributes: BTreeMap::from([(Valid(json::mesh::Semantic::Positions), positions)]),
            indices: Some(indices),
            material: None,
            mode: Valid(json::mesh::Mode::Triangles),
            targets: None,
            extensions: Default::default(),
            extras: Default::default(),
        };
        let mesh = self.root.push(json::Mesh {
            name: Some(name.to_owned()),
            primitives: vec![primitive],
            weights: None,
            extensions: Default::default(),
            extras: Default::default(),
        });
        let node = self.root.push(json::Node {
            mesh: Some(mesh),
            name: Some(name.to_owned()),
            ..Default::default()
        });
        self.nodes.push(node);
    }

    /// The `.glb` bytes: one buffer, one scene of every mesh.
    pub fn finish(mut self) -> Result<Vec<u8>, RenderError> {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.root.buffers.push(json::Buffer {
            byte_length: USize64::from(self.bin.len()),
            name: None,
            uri: None,
            extensions: Default::default(),
            extras: Default::default(),
        });
        let scene = self.root.push(json::Scene {
            name: None,
            nodes: self.nodes,
            extensions: Default::default(),
            extras: Default::default(),
        });
        self.root.scene = Some(scene);
        let text =
            json::serialize::to_vec(&self.root).map_err(|e| RenderError::Encode(e.to_string()))?;
        let glb = gltf::binary::Glb {
            header: gltf::binary::Header {
                magic: *b"glTF",
                version: 2,
                length: 0, // to_vec writes the real length
            },
            json: Cow::Owned(text),
            bin: Some(Cow::Owned(self.bin)),
        };
        glb.to_vec().map_err(|e| RenderError::Encode(e.to_string()))
    }
}
