//! A multi-material 3MF writer: one printable object made of several parts, each with a name,
//! a base material (name and display colour) and an extruder.
//!
//! No single file serves both slicer families (see `../shared/docs/3mf-for-slicers.md`), so there
//! are two [`Flavour`]s, both valid core 3MF:
//! - [`Flavour::Prusa`]: ONE mesh object holding every part's closed shell back to back, each
//!   with its own vertices, triangles grouped by part; `Metadata/Slic3r_PE_model.config` splits
//!   the triangle list into volumes (`firstid`/`lastid`) with a name, `ModelPart` type and a
//!   1-based extruder. The `slic3rpe:Version3mf` marker makes PrusaSlicer apply the build
//!   transform to the whole object.
//! - [`Flavour::Bambu`]: one mesh object per part plus an assembly object whose `<components>`
//!   reference them; `Metadata/model_settings.config` gives each part its extruder.
//!
//! Triangles carry their part's base material (`pid`/`p1`), and each mesh object names its
//! default (`pid`/`pindex`), as the core spec requires; the assembly object carries none. The
//! package is a deflate-compressed zip with fixed timestamps, so the same model gives the same
//! bytes. The writer only serializes: geometry is computed elsewhere.

use glam::Vec3;
use mesh::Mesh;
use std::fmt::Write as _;
use std::io::{Seek, Write};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

/// Which slicer family the file is laid out for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Flavour {
    Prusa,
    Bambu,
}

impl Flavour {
    pub fn name(self) -> &'static str {
        match self {
            Flavour::Prusa => "prusa",
            Flavour::Bambu => "bambu",
        }
    }

    /// The centre of the usual bed of this family, mm (Prusa MK3/MK4: 250 x 210; Bambu X1/P1:
    /// 256 x 256). [`on_bed`] places objects there.
    pub fn bed_center(self) -> [f32; 2] {
        match self {
            Flavour::Prusa => [125.0, 105.0],
            Flavour::Bambu => [128.0, 128.0],
        }
    }
}

impl std::str::FromStr for Flavour {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "prusa" | "prusaslicer" => Ok(Flavour::Prusa),
            "bambu" | "orca" | "bambustudio" | "orcaslicer" => Ok(Flavour::Bambu),
            _ => Err(format!("unknown slicer `{s}`: use prusa or bambu")),
        }
    }
}

/// A base material: a name and an sRGB display colour.
#[derive(Clone, Debug, PartialEq)]
pub struct Material {
    pub name: String,
    pub color: [u8; 3],
}

/// One part of the object.
#[derive(Clone, Debug)]
pub struct Part<'a> {
    pub name: String,
    /// A closed, outward mesh in mm.
    pub mesh: &'a Mesh,
    /// Index into [`Model::materials`].
    pub material: usize,
    /// 1-based extruder (tool) number.
    pub extruder: u32,
}

/// One object made of parts, placed by a translation on the build plate.
#[derive(Clone, Debug)]
pub struct Model<'a> {
    pub name: String,
    pub materials: Vec<Material>,
    pub parts: Vec<Part<'a>>,
    /// Moves the object from its mesh coordinates to the plate (the build item transform), mm.
    pub translation: Vec3,
}

/// The translation that puts meshes on a bed: lowest point at z = 0, bounding-box centre over
/// the flavour's bed centre.
pub fn on_bed(meshes: &[&Mesh], flavour: Flavour) -> Vec3 {
    let mut b = mesh::Aabb::EMPTY;
    for m in meshes {
        b = b.union(&mesh::bounding_box(&m.positions));
    }
    let c = b.center();
    let [x, y] = flavour.bed_center();
    Vec3::new(x - c.x, y - c.y, -b.min.z)
}

/// Writes the model as a 3MF package.
pub fn write_3mf<W: Write + Seek>(out: W, model: &Model, flavour: Flavour) -> std::io::Result<W> {
    let mut zip = ZipWriter::new(out);
    let options = SimpleFileOptions::default()
        .compression_method(CompressionMethod::Deflated)
        .compression_level(Some(6))
        .last_modified_time(DateTime::default())
        .system(zip::System::Unix)
        .unix_permissions(0o644);
    let entries = [
        ("[Content_Types].xml", content_types()),
        ("_rels/.rels", relationships()),
        ("3D/3dmodel.model", model_xml(model, flavour)),
        match flavour {
            Flavour::Prusa => ("Metadata/Slic3r_PE_model.config", prusa_config(model)),
            Flavour::Bambu => ("Metadata/model_settings.config", bambu_config(model)),
        },
    ];
    for (name, text) in entries {
        zip.start_file(name, options)
            .map_err(std::io::Error::other)?;
        zip.write_all(text.as_bytes())?;
    }
    zip.finish().map_err(std::io::Error::other)
}

/// The `[Content_Types].xml` part.
pub fn content_types() -> String {
    concat!(
        r#"<?xml version="1.0" encoding="UTF-8"?>"#,
        "\n",
        r#"<Types xmlns="http://schemas.openxmlformats.org/package/2006/content-types">"#,
        "\n",
        r#" <Default Extension="rels" ContentType="application/vnd.openxmlformats-package.relationships+xml"/>"#,
        "\n",
        r#" <Default Extension="model" ContentType="application/vnd.ms-package.3dmanufacturing-3dmodel+xml"/>"#,
        "\n",
        r#" <Default Extension="config" ContentType="application/xml"/>"#,
        "\n",
        "</Types>\n"
    )
    .to_string()
}

/// The `_rels/.rels` part.
pub fn relationships() -> String {
    concat!(
        r#"<?xml version="1.0" encoding="UTF-8"?>"#,
        "\n",
        r#"<Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships">"#,
        "\n",
        r#" <Relationship Target="/3D/3dmodel.model" Id="rel0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/>"#,
        "\n",
        "</Relationships>\n"
    )
    .to_string()
}

/// Id of the basematerials resource; objects follow from 2.
const MATERIALS_ID: u32 = 1;

/// The object ids: Prusa has one mesh object (2); Bambu has one per part (2..) then the assembly.
fn assembly_id(model: &Model) -> u32 {
    2 + model.parts.len() as u32
}

/// The `3D/3dmodel.model` part.
pub fn model_xml(model: &Model, flavour: Flavour) -> String {
    let triangles: usize = model.parts.iter().map(|p| p.mesh.faces.len()).sum();
    let mut s = String::with_capacity(64 * triangles + 1024);
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    s.push_str("<model unit=\"millimeter\" xml:lang=\"en-US\" xmlns=\"http://schemas.microsoft.com/3dmanufacturing/core/2015/02\"");
    if flavour == Flavour::Prusa {
        s.push_str(" xmlns:slic3rpe=\"http://schemas.slic3r.org/3mf/2017/06\">\n");
        s.push_str(" <metadata name=\"slic3rpe:Version3mf\">1</metadata>\n");
    } else {
        s.push_str(">\n");
    }
    let _ = writeln!(
        s,
        " <metadata name=\"Title\">{}</metadata>",
        xml_escape(&model.name)
    );
    s.push_str(" <metadata name=\"Application\">tactile</metadata>\n");
    s.push_str(" <resources>\n");
    let _ = writeln!(s, "  <basematerials id=\"{MATERIALS_ID}\">");
    for m in &model.materials {
        let [r, g, b] = m.color;
        let _ = writeln!(
            s,
            "   <base name=\"{}\" displaycolor=\"#{r:02X}{g:02X}{b:02X}\"/>",
            xml_escape(&m.name)
        );
    }
    s.push_str("  </basematerials>\n");
    let default_material = model.parts.first().map_or(0, |p| p.material);
    match flavour {
        Flavour::Prusa => {
            let _ = writeln!(
                s,
                "  <object id=\"2\" type=\"model\" name=\"{}\" pid=\"{MATERIALS_ID}\" pindex=\"{default_material}\">",
                xml_escape(&model.name)
            );
            s.push_str("   <mesh>\n    <vertices>\n");
            for p in &model.parts {
                write_vertices(&mut s, p.mesh);
            }
            s.push_str("    </vertices>\n    <triangles>\n");
            let mut offset = 0u32;
            for p in &model.parts {
                write_triangles(&mut s, p.mesh, offset, p.material);
                offset += p.mesh.positions.len() as u32;
            }
            s.push_str("    </triangles>\n   </mesh>\n  </object>\n");
        }
        Flavour::Bambu => {
            for (i, p) in model.parts.iter().enumerate() {
                let _ = writeln!(
                    s,
                    "  <object id=\"{}\" type=\"model\" name=\"{}\" pid=\"{MATERIALS_ID}\" pindex=\"{}\">",
                    2 + i,
                    xml_escape(&p.name),
                    p.material
                );
                s.push_str("   <mesh>\n    <vertices>\n");
                write_vertices(&mut s, p.mesh);
                s.push_str("    </vertices>\n    <triangles>\n");
                write_triangles(&mut s, p.mesh, 0, p.material);
                s.push_str("    </triangles>\n   </mesh>\n  </object>\n");
            }
            let _ = writeln!(
                s,
                "  <object id=\"{}\" type=\"model\" name=\"{}\">\n   <components>",
                assembly_id(model),
                xml_escape(&model.name)
            );
            for i in 0..model.parts.len() {
                let _ = writeln!(s, "    <component objectid=\"{}\"/>", 2 + i);
            }
            s.push_str("   </components>\n  </object>\n");
        }
    }
    s.push_str(" </resources>\n <build>\n");
    let t = model.translation;
    let object = match flavour {
        Flavour::Prusa => 2,
        Flavour::Bambu => assembly_id(model),
    };
    let _ = writeln!(
        s,
        "  <item objectid=\"{object}\" transform=\"1 0 0 0 1 0 0 0 1 {} {} {}\"/>",
        t.x, t.y, t.z
    );
    s.push_str(" </build>\n</model>\n");
    s
}

fn write_vertices(s: &mut String, m: &Mesh) {
    for p in &m.positions {
        let _ = writeln!(
            s,
            "     <vertex x=\"{}\" y=\"{}\" z=\"{}\"/>",
            p.x, p.y, p.z
        );
    }
}

fn write_triangles(s: &mut String, m: &Mesh, offset: u32, material: usize) {
    for f in &m.faces {
        let _ = writeln!(
            s,
            "     <triangle v1=\"{}\" v2=\"{}\" v3=\"{}\" pid=\"{MATERIALS_ID}\" p1=\"{material}\"/>",
            f[0] + offset,
            f[1] + offset,
            f[2] + offset
        );
    }
}

/// `Metadata/Slic3r_PE_model.config`: the triangle range, name, type and extruder of each part.
pub fn prusa_config(model: &Model) -> String {
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<config>\n");
    s.push_str(" <object id=\"2\" instances_count=\"1\">\n");
    let _ = writeln!(
        s,
        "  <metadata type=\"object\" key=\"name\" value=\"{}\"/>",
        xml_escape(&model.name)
    );
    let mut first = 0usize;
    for p in &model.parts {
        let last = first + p.mesh.faces.len() - 1;
        let _ = writeln!(s, "  <volume firstid=\"{first}\" lastid=\"{last}\">");
        let _ = writeln!(
            s,
            "   <metadata type=\"volume\" key=\"name\" value=\"{}\"/>",
            xml_escape(&p.name)
        );
        s.push_str("   <metadata type=\"volume\" key=\"volume_type\" value=\"ModelPart\"/>\n");
        let _ = writeln!(
            s,
            "   <metadata type=\"volume\" key=\"extruder\" value=\"{}\"/>",
            p.extruder
        );
        s.push_str("  </volume>\n");
        first = last + 1;
    }
    s.push_str(" </object>\n</config>\n");
    s
}

/// `Metadata/model_settings.config`: the assembly's name and each part's extruder.
pub fn bambu_config(model: &Model) -> String {
    let mut s = String::new();
    s.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<config>\n");
    let _ = writeln!(s, "  <object id=\"{}\">", assembly_id(model));
    let _ = writeln!(
        s,
        "    <metadata key=\"name\" value=\"{}\"/>",
        xml_escape(&model.name)
    );
    let first_extruder = model.parts.first().map_or(1, |p| p.extruder);
    let _ = writeln!(
        s,
        "    <metadata key=\"extruder\" value=\"{first_extruder}\"/>"
    );
    for (i, p) in model.parts.iter().enumerate() {
        let _ = writeln!(s, "    <part id=\"{}\" subtype=\"normal_part\">", 2 + i);
        let _ = writeln!(
            s,
            "      <metadata key=\"name\" value=\"{}\"/>",
            xml_escape(&p.name)
        );
        let _ = writeln!(
            s,
            "      <metadata key=\"extruder\" value=\"{}\"/>",
            p.extruder
        );
        s.push_str("    </part>\n");
    }
    s.push_str("  </object>\n</config>\n");
    s
}

/// Escapes text for an XML attribute or element.
pub fn xml_escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' && c != '\r' => {}
            c => out.push(c),
        }
    }
    out
}
