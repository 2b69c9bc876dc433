//! PLY, ASCII and binary (little- and big-endian). Vertex properties beyond x, y and z are kept:
//! `red`/`green`/`blue` as colours, every other scalar (such as `saliency`) by name.

use crate::{Format, ReadError};
use glam::Vec3;
use mesh::{Attributes, Mesh};
use std::io::{BufWriter, Write};

const F: Format = Format::Ply;
/// A header longer than this is not a PLY header.
const MAX_HEADER: usize = 1 << 20;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Ty {
    I8,
    U8,
    I16,
    U16,
    I32,
    U32,
    F32,
    F64,
}

impl Ty {
    fn parse(s: &str) -> Option<Ty> {
        Some(match s {
            "char" | "int8" => Ty::I8,
            "uchar" | "uint8" => Ty::U8,
            "short" | "int16" => Ty::I16,
            "ushort" | "uint16" => Ty::U16,
            "int" | "int32" => Ty::I32,
            "uint" | "uint32" => Ty::U32,
            "float" | "float32" => Ty::F32,
            "double" | "float64" => Ty::F64,
            _ => return None,
        })
    }

    fn size(self) -> usize {
        match self {
            Ty::I8 | Ty::U8 => 1,
            Ty::I16 | Ty::U16 => 2,
            Ty::I32 | Ty::U32 | Ty::F32 => 4,
            Ty::F64 => 8,
        }
    }

    fn is_integer(self) -> bool {
        !matches!(self, Ty::F32 | Ty::F64)
    }
}

#[derive(Clone, Debug)]
enum Prop {
    Scalar { name: String, ty: Ty },
    List { name: String, count: Ty, item: Ty },
}

impl Prop {
    fn name(&self) -> &str {
        match self {
            Prop::Scalar { name, .. } | Prop::List { name, .. } => name,
        }
    }
    fn min_size(&self) -> usize {
        match self {
            Prop::Scalar { ty, .. } => ty.size(),
            Prop::List { count, .. } => count.size(),
        }
    }
}

#[derive(Clone, Debug)]
struct Element {
    name: String,
    count: u64,
    props: Vec<Prop>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Encoding_ {
    Ascii,
    Le,
    Be,
}

/// How [`write_ply`] encodes the data.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Encoding {
    Ascii,
    BinaryLittleEndian,
}

/// A cursor over the data section that reads typed values and knows where it is.
enum Data<'a> {
    Binary {
        bytes: &'a [u8],
        pos: usize,
        big: bool,
    },
    Ascii {
        tokens: std::iter::Peekable<Tokens<'a>>,
        line: usize,
    },
}

struct Tokens<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
}

impl<'a> Iterator for Tokens<'a> {
    type Item = (&'a str, usize);
    fn next(&mut self) -> Option<(&'a str, usize)> {
        let b = self.text.as_bytes();
        while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
            if b[self.pos] == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
        if self.pos >= b.len() {
            return None;
        }
        let start = self.pos;
        while self.pos < b.len() && !b[self.pos].is_ascii_whitespace() {
            self.pos += 1;
        }
        Some((&self.text[start..self.pos], self.line))
    }
}

impl Data<'_> {
    fn remaining_bytes(&self) -> usize {
        match self {
            Data::Binary { bytes, pos, .. } => bytes.len() - pos,
            Data::Ascii { .. } => usize::MAX,
        }
    }

    fn err(&self, message: String) -> ReadError {
        match self {
            Data::Binary { pos, .. } => ReadError::binary(F, *pos, message),
            Data::Ascii { line, .. } => ReadError::syntax(F, *line, message),
        }
    }

    fn read(&mut self, ty: Ty) -> Result<f64, ReadError> {
        match self {
            Data::Binary { bytes, pos, big } => {
                let n = ty.size();
                if *pos + n > bytes.len() {
                    let p = *pos;
                    return Err(ReadError::binary(
                        F,
                        p,
                        "truncated: the file ends inside the data the header describes",
                    ));
                }
                let s = &bytes[*pos..*pos + n];
                *pos += n;
                macro_rules! get {
                    ($t:ty) => {{
                        let a = s.try_into().unwrap();
                        (if *big {
                            <$t>::from_be_bytes(a)
                        } else {
                            <$t>::from_le_bytes(a)
                        }) as f64
                    }};
                }
                Ok(match ty {
                    Ty::I8 => s[0] as i8 as f64,
                    Ty::U8 => s[0] as f64,
                    Ty::I16 => get!(i16),
                    Ty::U16 => get!(u16),
                    Ty::I32 => get!(i32),
                    Ty::U32 => get!(u32),
                    Ty::F32 => get!(f32),
                    Ty::F64 => get!(f64),
                })
            }
            Data::Ascii { tokens, line } => {
                let Some((tok, l)) = tokens.next() else {
                    return Err(ReadError::syntax(
                        F,
                        *line,
                        "the file ends before all elements the header declares",
                    ));
                };
                *line = l;
                let v: f64 = tok
                    .parse()
                    .map_err(|_| ReadError::syntax(F, l, format!("`{tok}` is not a number")))?;
                if ty.is_integer() && v.fract() != 0.0 {
                    return Err(ReadError::syntax(
                        F,
                        l,
                        format!("`{tok}` should be an integer"),
                    ));
                }
                Ok(v)
            }
        }
    }
}

/// Reads a PLY file into a mesh (polygons fan-triangulated) and its extra vertex properties.
pub fn read_ply(bytes: &[u8]) -> Result<(Mesh, Attributes), ReadError> {
    let (elements, encoding, data_start, header_lines) = parse_header(bytes)?;
    let mut data = match encoding {
        Encoding_::Le | Encoding_::Be => Data::Binary {
            bytes,
            pos: data_start,
            big: encoding == Encoding_::Be,
        },
        Encoding_::Ascii => {
            let text = std::str::from_utf8(&bytes[data_start..]).map_err(|e| {
                ReadError::binary(
                    F,
                    data_start + e.valid_up_to(),
                    "ASCII PLY data that is not text",
                )
            })?;
            Data::Ascii {
                tokens: Tokens {
                    text,
                    pos: 0,
                    line: header_lines + 1,
                }
                .peekable(),
                line: header_lines + 1,
            }
        }
    };
    let mut positions: Vec<Vec3> = Vec::new();
    let mut faces: Vec<[u32; 3]> = Vec::new();
    let mut attributes = Attributes::default();
    let mut have_vertices = false;
    for el in &elements {
        // Never reserve more than the remaining bytes could possibly hold.
        let min_record: usize = el.props.iter().map(Prop::min_size).sum::<usize>().max(1);
        if let Data::Binary { .. } = data {
            let room = data.remaining_bytes() / min_record;
            if el.count > room as u64 {
                return Err(data.err(format!(
                    "the header declares {} `{}` elements of at least {min_record} bytes each, but only {} bytes follow: room for {room} at most",
                    el.count, el.name, data.remaining_bytes()
                )));
            }
        }
        let reserve = (el.count as usize)
            .min(data.remaining_bytes() / min_record)
            .min(1 << 24);
        match el.name.as_str() {
            "vertex" if !have_vertices => {
                have_vertices = true;
                read_vertices(&mut data, el, reserve, &mut positions, &mut attributes)?;
            }
            "face" => read_faces(&mut data, el, reserve, positions.len(), &mut faces)?,
            _ => skip_element(&mut data, el)?,
        }
    }
    if !have_vertices {
        return Err(ReadError::invalid(F, "no `vertex` element in the header"));
    }
    Ok((
        Mesh {
            positions,
            faces,
            parts: None,
        },
        attributes,
    ))
}

fn parse_header(bytes: &[u8]) -> Result<(Vec<Element>, Encoding_, usize, usize), ReadError> {
    let end = find_end_header(bytes)?;
    let header = std::str::from_utf8(&bytes[..end.0])
        .map_err(|_| ReadError::invalid(F, "the header is not ASCII text"))?;
    let mut lines = header.lines().enumerate();
    match lines.next() {
        Some((_, "ply")) => {}
        _ => return Err(ReadError::syntax(F, 1, "the first line must be `ply`")),
    }
    let mut encoding = None;
    let mut elements: Vec<Element> = Vec::new();
    for (i, line) in lines {
        let n = i + 1;
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.as_slice() {
            [] | ["comment", ..] | ["obj_info", ..] => {}
            ["format", f, _version] => {
                encoding = Some(match *f {
                    "ascii" => Encoding_::Ascii,
                    "binary_little_endian" => Encoding_::Le,
                    "binary_big_endian" => Encoding_::Be,
                    other => {
                        return Err(ReadError::syntax(
                            F,
                            n,
                            format!(
                                "unknown PLY format `{other}`: expected ascii, binary_little_endian or binary_big_endian"
                            ),
                        ));
                    }
                })
            }
            ["element", name, count] => {
                let count: u64 = count.parse().map_err(|_| {
                    ReadError::syntax(
                        F,
                        n,
                        format!("element count `{count}` is not a whole number"),
                    )
                })?;
                elements.push(Element {
                    name: name.to_string(),
                    count,
                    props: Vec::new(),
                });
            }
            ["property", "list", c, t, name] => {
                let el = elements
                    .last_mut()
                    .ok_or_else(|| ReadError::syntax(F, n, "a property before any element"))?;
                let count = Ty::parse(c).filter(|t| t.is_integer()).ok_or_else(|| {
                    ReadError::syntax(
                        F,
                        n,
                        format!("list count type `{c}` must be an integer type"),
                    )
                })?;
                let item = Ty::parse(t).ok_or_else(|| {
                    ReadError::syntax(F, n, format!("unknown property type `{t}`"))
                })?;
                el.props.push(Prop::List {
                    name: name.to_string(),
                    count,
                    item,
                });
            }
            ["property", t, name] => {
                let el = elements
                    .last_mut()
                    .ok_or_else(|| ReadError::syntax(F, n, "a property before any element"))?;
                let ty = Ty::parse(t).ok_or_else(|| {
                    ReadError::syntax(F, n, format!("unknown property type `{t}`"))
                })?;
                el.props.push(Prop::Scalar {
                    name: name.to_string(),
                    ty,
                });
            }
            _ => {
                return Err(ReadError::syntax(
                    F,
                    n,
                    format!("cannot read header line `{line}`"),
                ));
            }
        }
    }
    let encoding =
        encoding.ok_or_else(|| ReadError::invalid(F, "the header has no `format` line"))?;
    Ok((elements, encoding, end.1, header.lines().count() + 1))
}

/// Returns (end of the header text, start of the data).
fn find_end_header(bytes: &[u8]) -> Result<(usize, usize), ReadError> {
    let limit = bytes.len().min(MAX_HEADER);
    let key = b"end_header";
    let mut i = 0;
    while i + key.len() <= limit {
        let at_line_start = i == 0 || bytes[i - 1] == b'\n';
        if at_line_start && &bytes[i..i + key.len()] == key {
            let mut j = i + key.len();
            while j < bytes.len() && bytes[j] == b' ' {
                j += 1;
            }
            if j < bytes.len() && bytes[j] == b'\r' {
                j += 1;
            }
            if j < bytes.len() && bytes[j] == b'\n' {
                j += 1;
            }
            return Ok((i, j));
        }
        i += 1;
    }
    Err(ReadError::invalid(
        F,
        "no `end_header` line in the first megabyte: not a PLY file, or a damaged one",
    ))
}

fn read_vertices(
    data: &mut Data,
    el: &Element,
    reserve: usize,
    positions: &mut Vec<Vec3>,
    attributes: &mut Attributes,
) -> Result<(), ReadError> {
    let index = |n: &str| el.props.iter().position(|p| p.name() == n);
    let (Some(ix), Some(iy), Some(iz)) = (index("x"), index("y"), index("z")) else {
        return Err(ReadError::invalid(
            F,
            "the vertex element has no x, y and z properties",
        ));
    };
    let colour = |names: [&str; 2]| names.iter().find_map(|n| index(n));
    let rgb = [
        colour(["red", "r"]),
        colour(["green", "g"]),
        colour(["blue", "b"]),
    ];
    let has_rgb = rgb.iter().all(Option::is_some);
    let is_colour = |i: usize| has_rgb && rgb.contains(&Some(i));
    let extra: Vec<usize> = (0..el.props.len())
        .filter(|&i| {
            ![ix, iy, iz].contains(&i)
                && !is_colour(i)
                && matches!(el.props[i], Prop::Scalar { .. })
        })
        .collect();
    let mut scalars: Vec<Vec<f32>> = extra.iter().map(|_| Vec::with_capacity(reserve)).collect();
    let mut colors: Vec<[u8; 3]> = Vec::new();
    positions.reserve(reserve);
    let mut values = vec![0f64; el.props.len()];
    for v in 0..el.count {
        for (i, p) in el.props.iter().enumerate() {
            values[i] = match p {
                Prop::Scalar { ty, .. } => data.read(*ty)?,
                Prop::List { count, item, .. } => {
                    skip_list(data, *count, *item)?;
                    0.0
                }
            };
        }
        let pos = Vec3::new(values[ix] as f32, values[iy] as f32, values[iz] as f32);
        if !pos.is_finite() {
            return Err(data.err(format!(
                "vertex {v} has a coordinate that is not a finite number: {pos:?}"
            )));
        }
        positions.push(pos);
        for (k, &i) in extra.iter().enumerate() {
            scalars[k].push(values[i] as f32);
        }
        if has_rgb {
            let c = |slot: Option<usize>| {
                let i = slot.unwrap();
                let x = values[i];
                match &el.props[i] {
                    Prop::Scalar {
                        ty: Ty::F32 | Ty::F64,
                        ..
                    } => (x.clamp(0.0, 1.0) * 255.0).round() as u8,
                    _ => x.clamp(0.0, 255.0) as u8,
                }
            };
            colors.push([c(rgb[0]), c(rgb[1]), c(rgb[2])]);
        }
    }
    for (k, &i) in extra.iter().enumerate() {
        attributes.scalars.insert(
            el.props[i].name().to_string(),
            std::mem::take(&mut scalars[k]),
        );
    }
    if has_rgb {
        attributes.colors = Some(colors);
    }
    Ok(())
}

fn read_list_len(data: &mut Data, count: Ty, item: Ty) -> Result<usize, ReadError> {
    let n = data.read(count)?;
    if n < 0.0 {
        return Err(data.err(format!("a list length of {n}")));
    }
    let n = n as usize;
    if n.saturating_mul(item.size()) > data.remaining_bytes() {
        return Err(data.err(format!(
            "a list of {n} items does not fit in the {} bytes left in the file",
            data.remaining_bytes()
        )));
    }
    Ok(n)
}

fn skip_list(data: &mut Data, count: Ty, item: Ty) -> Result<(), ReadError> {
    let n = read_list_len(data, count, item)?;
    for _ in 0..n {
        data.read(item)?;
    }
    Ok(())
}

fn read_faces(
    data: &mut Data,
    el: &Element,
    reserve: usize,
    vertex_count: usize,
    faces: &mut Vec<[u32; 3]>,
) -> Result<(), ReadError> {
    let Some(vi) = el
        .props
        .iter()
        .position(|p| matches!(p.name(), "vertex_indices" | "vertex_index"))
    else {
        return Err(ReadError::invalid(
            F,
            "the face element has no vertex_indices list",
        ));
    };
    if !matches!(el.props[vi], Prop::List { .. }) {
        return Err(ReadError::invalid(
            F,
            "the face property vertex_indices is not a list",
        ));
    }
    faces.reserve(reserve);
    let mut corners: Vec<u32> = Vec::new();
    for f in 0..el.count {
        for (i, p) in el.props.iter().enumerate() {
            match p {
                Prop::Scalar { ty, .. } => {
                    data.read(*ty)?;
                }
                Prop::List { count, item, .. } if i == vi => {
                    let n = read_list_len(data, *count, *item)?;
                    if n < 3 {
                        return Err(
                            data.err(format!("face {f} has {n} corners; a face needs at least 3"))
                        );
                    }
                    corners.clear();
                    for _ in 0..n {
                        let x = data.read(*item)?;
                        if x < 0.0 || x >= vertex_count as f64 {
                            return Err(data.err(format!(
                                "face {f} names vertex {x}, but there are {vertex_count} vertices (0 to {})",
                                vertex_count.saturating_sub(1)
                            )));
                        }
                        corners.push(x as u32);
                    }
                    for k in 1..n - 1 {
                        faces.push([corners[0], corners[k], corners[k + 1]]);
                    }
                }
                Prop::List { count, item, .. } => skip_list(data, *count, *item)?,
            }
        }
    }
    Ok(())
}

fn skip_element(data: &mut Data, el: &Element) -> Result<(), ReadError> {
    for _ in 0..el.count {
        for p in &el.props {
            match p {
                Prop::Scalar { ty, .. } => {
                    data.read(*ty)?;
                }
                Prop::List { count, item, .. } => skip_list(data, *count, *item)?,
            }
        }
    }
    Ok(())
}

fn valid_name(name: &str) -> String {
    name.chars()
        .map(|c| if c.is_ascii_graphic() { c } else { '_' })
        .collect()
}

/// Writes PLY with float x, y, z, one float property per attribute scalar (in name order), uchar
/// red, green, blue when colours are present, and `list uchar int vertex_indices` faces.
pub fn write_ply(
    w: &mut impl Write,
    mesh: &Mesh,
    attributes: &Attributes,
    encoding: Encoding,
) -> std::io::Result<()> {
    let mut w = BufWriter::new(w);
    let n = mesh.positions.len();
    let scalars: Vec<(&String, &Vec<f32>)> = attributes
        .scalars
        .iter()
        .filter(|(_, v)| v.len() == n)
        .collect();
    let colors = attributes.colors.as_ref().filter(|c| c.len() == n);
    writeln!(w, "ply")?;
    writeln!(
        w,
        "format {} 1.0",
        if encoding == Encoding::Ascii {
            "ascii"
        } else {
            "binary_little_endian"
        }
    )?;
    writeln!(w, "comment written by tactile; units: millimetres")?;
    writeln!(w, "element vertex {n}")?;
    for c in ["x", "y", "z"] {
        writeln!(w, "property float {c}")?;
    }
    for (name, _) in &scalars {
        writeln!(w, "property float {}", valid_name(name))?;
    }
    if colors.is_some() {
        for c in ["red", "green", "blue"] {
            writeln!(w, "property uchar {c}")?;
        }
    }
    writeln!(w, "element face {}", mesh.faces.len())?;
    writeln!(w, "property list uchar int vertex_indices")?;
    writeln!(w, "end_header")?;
    match encoding {
        Encoding::BinaryLittleEndian => {
            let mut buf = Vec::with_capacity(n * (12 + 4 * scalars.len() + 3));
            for (i, p) in mesh.positions.iter().enumerate() {
                for c in p.to_array() {
                    buf.extend_from_slice(&c.to_le_bytes());
                }
                for (_, v) in &scalars {
                    buf.extend_from_slice(&v[i].to_le_bytes());
                }
                if let Some(c) = colors {
                    buf.extend_from_slice(&c[i]);
                }
            }
            w.write_all(&buf)?;
            let mut buf = Vec::with_capacity(mesh.faces.len() * 13);
            for f in &mesh.faces {
                buf.push(3u8);
                for &v in f {
                    buf.extend_from_slice(&(v as i32).to_le_bytes());
                }
            }
            w.write_all(&buf)?;
        }
        Encoding::Ascii => {
            for (i, p) in mesh.positions.iter().enumerate() {
                write!(w, "{} {} {}", p.x, p.y, p.z)?;
                for (_, v) in &scalars {
                    write!(w, " {}", v[i])?;
                }
                if let Some(c) = colors {
                    write!(w, " {} {} {}", c[i][0], c[i][1], c[i][2])?;
                }
                writeln!(w)?;
            }
            for f in &mesh.faces {
                writeln!(w, "3 {} {} {}", f[0], f[1], f[2])?;
            }
        }
    }
    w.flush()
}
