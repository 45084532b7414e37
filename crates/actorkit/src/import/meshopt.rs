//! `EXT_meshopt_compression`: buffer views stored compressed by meshoptimizer's codecs (as
//! gltfpack `-c` writes them), decoded into the uncompressed layout their fallback buffer
//! describes, so the rest of the glTF reader sees plain data. The bitstreams (attributes,
//! triangles, indices) and the filters (octahedral, quaternion, exponential) follow the
//! extension's specification, Appendices A and B. Every read is bounds-checked: a damaged
//! stream is an error naming its buffer view, never a panic, and no count in the file sizes an
//! allocation beyond what the input's length allows.

use serde_json::Value;

pub const NAME: &str = "EXT_meshopt_compression";

/// At most this many bytes come out per compressed byte (the attribute codec's best case: a
/// group of 16 equal bytes costs 2 header bits), plus a little per view.
const MAX_EXPANSION: usize = 64;
const PER_VIEW_SLACK: usize = 1 << 16;

/// One compressed view as the extension describes it.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// Where the compressed bytes are.
    pub buffer: usize,
    pub offset: usize,
    pub length: usize,
    /// The decoded layout: `count` elements of `stride` bytes.
    pub stride: usize,
    pub count: usize,
    pub mode: Mode,
    pub filter: Filter,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Attributes,
    Triangles,
    Indices,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Filter {
    None,
    Octahedral,
    Quaternion,
    Exponential,
}

/// The compressed views of a document (`bufferViews[i]` → its extension), checked against the
/// extension's rules.
pub fn views(doc: &Value) -> Result<Vec<(usize, View)>, String> {
    let mut out = Vec::new();
    let views = doc.get("bufferViews").and_then(Value::as_array).map(Vec::as_slice).unwrap_or_default();
    for (i, v) in views.iter().enumerate() {
        let Some(e) = v.get("extensions").and_then(|x| x.get(NAME)) else { continue };
        let at = |what: &str| format!("bufferViews[{i}].extensions.{NAME}: {what}");
        let int = |k: &str| e.get(k).and_then(Value::as_u64).map(|x| x as usize);
        let need = |k: &str| int(k).ok_or_else(|| at(&format!("\"{k}\" is missing or not a count")));
        let mode = match e.get("mode").and_then(Value::as_str) {
            Some("ATTRIBUTES") => Mode::Attributes,
            Some("TRIANGLES") => Mode::Triangles,
            Some("INDICES") => Mode::Indices,
            other => return Err(at(&format!("mode {other:?} is not ATTRIBUTES, TRIANGLES or INDICES"))),
        };
        let filter = match e.get("filter").and_then(Value::as_str) {
            None | Some("NONE") => Filter::None,
            Some("OCTAHEDRAL") => Filter::Octahedral,
            Some("QUATERNION") => Filter::Quaternion,
            Some("EXPONENTIAL") => Filter::Exponential,
            Some(other) => return Err(at(&format!("filter \"{other}\" is not one the extension defines"))),
        };
        let view = View {
            buffer: need("buffer")?,
            offset: int("byteOffset").unwrap_or(0),
            length: need("byteLength")?,
            stride: need("byteStride")?,
            count: need("count")?,
            mode,
            filter,
        };
        check(&view).map_err(|w| at(&w))?;
        out.push((i, view));
    }
    Ok(out)
}

/// The buffers that only stand in for decoded data (marked `fallback`, or without data of
/// their own behind a compressed view): the reader makes them from the decoded views.
pub fn fallback_buffers(doc: &Value, compressed: &[(usize, View)]) -> Vec<usize> {
    let buffers = doc.get("buffers").and_then(Value::as_array).map(Vec::as_slice).unwrap_or_default();
    let views = doc.get("bufferViews").and_then(Value::as_array).map(Vec::as_slice).unwrap_or_default();
    let parent = |i: usize| views.get(i).and_then(|v| v.get("buffer")).and_then(Value::as_u64).map(|b| b as usize);
    (0..buffers.len())
        .filter(|&b| {
            let marked = buffers[b].get("extensions").and_then(|e| e.get(NAME)).and_then(|e| e.get("fallback"));
            let no_data = buffers[b].get("uri").is_none() && b > 0;
            marked.and_then(Value::as_bool) == Some(true)
                || (no_data && compressed.iter().any(|(i, _)| parent(*i) == Some(b)))
        })
        .collect()
}

/// Decodes every compressed view into its place in its (fallback) buffer, which grows to hold
/// the views that use it (never beyond what the compressed bytes can give).
pub fn decode_into(
    doc: &Value,
    compressed: &[(usize, View)],
    buffers: &mut [Vec<u8>],
    file_bytes: usize,
) -> Result<(), String> {
    let mut room = file_bytes.saturating_mul(MAX_EXPANSION).saturating_add(PER_VIEW_SLACK);
    let views = doc.get("bufferViews").and_then(Value::as_array).map(Vec::as_slice).unwrap_or_default();
    for (i, v) in compressed {
        let at = |what: String| format!("bufferViews[{i}]: {what}");
        let field = |k: &str| views[*i].get(k).and_then(Value::as_u64).map(|x| x as usize);
        let (Some(parent), Some(length)) = (field("buffer"), field("byteLength")) else {
            return Err(at("a compressed view needs its buffer and byteLength".into()));
        };
        let offset = field("byteOffset").unwrap_or(0);
        if length != v.count * v.stride {
            return Err(at(format!("byteLength {length} is not count × byteStride = {}", v.count * v.stride)));
        }
        let source = buffers
            .get(v.buffer)
            .ok_or_else(|| at(format!("the compressed data's buffer {} does not exist", v.buffer)))?;
        let end = v.offset.checked_add(v.length).filter(|&e| e <= source.len());
        let data = &source[v.offset..end.ok_or_else(|| at("the compressed data reaches past its buffer".into()))?];
        let decoded = decode(v, data).map_err(|e| at(format!("{NAME}: {e}")))?;
        if parent == v.buffer || parent >= buffers.len() {
            return Err(at(format!("buffer {parent} cannot take the decoded data")));
        }
        let target = &mut buffers[parent];
        let end = offset.checked_add(length).ok_or_else(|| at("the view's place overflows".into()))?;
        if target.len() < end {
            // Offsets are the file's numbers: the buffers grow only as far as its bytes allow.
            let grow = end - target.len();
            if grow > room {
                return Err(at(format!(
                    "decoded data at byte {offset} of buffer {parent} reaches past what the file can hold"
                )));
            }
            room -= grow;
            target.resize(end, 0);
        }
        target[offset..end].copy_from_slice(&decoded);
    }
    Ok(())
}

/// The extension's rules on a view's layout, mode and filter.
fn check(v: &View) -> Result<(), String> {
    let s = v.stride;
    let ok = match v.mode {
        Mode::Attributes => s > 0 && s % 4 == 0 && s <= 256,
        Mode::Triangles => (s == 2 || s == 4) && v.count % 3 == 0 && v.filter == Filter::None,
        Mode::Indices => (s == 2 || s == 4) && v.filter == Filter::None,
    };
    let filter_ok = match v.filter {
        Filter::None => true,
        Filter::Octahedral => s == 4 || s == 8,
        Filter::Quaternion => s == 8,
        Filter::Exponential => s % 4 == 0,
    };
    if !(ok && filter_ok) {
        return Err(format!(
            "a {:?} view with stride {s}, {} elements and filter {:?} breaks the extension's rules",
            v.mode, v.count, v.filter
        ));
    }
    let decoded = v.count.checked_mul(s).ok_or("the decoded size overflows")?;
    if decoded > v.length.saturating_mul(MAX_EXPANSION).saturating_add(PER_VIEW_SLACK) {
        return Err(format!("{decoded} bytes cannot come from {} compressed bytes", v.length));
    }
    Ok(())
}

/// Decodes a view's compressed bytes into `count × stride` bytes.
pub fn decode(v: &View, data: &[u8]) -> Result<Vec<u8>, String> {
    let mut out = match v.mode {
        Mode::Attributes => attributes(data, v.count, v.stride)?,
        Mode::Triangles => triangles(data, v.count, v.stride)?,
        Mode::Indices => indices(data, v.count, v.stride)?,
    };
    apply_filter(&mut out, v.stride, v.filter);
    Ok(out)
}

/// A reader over a byte range that says where it ran out.
struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl Bytes<'_> {
    fn byte(&mut self) -> Result<u8, String> {
        let b = *self.data.get(self.at).ok_or_else(|| format!("the stream ends early (byte {})", self.at))?;
        self.at += 1;
        Ok(b)
    }
    fn take(&mut self, n: usize) -> Result<&[u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.data.len());
        let end = end.ok_or_else(|| format!("the stream ends early ({n} bytes wanted at byte {})", self.at))?;
        let s = &self.data[self.at..end];
        self.at = end;
        Ok(s)
    }
    /// An unsigned LEB128 value of at most 32 bits.
    fn varint(&mut self) -> Result<u32, String> {
        let mut v = 0u32;
        for shift in (0..35).step_by(7) {
            let b = self.byte()?;
            v |= ((b & 0x7f) as u32).checked_shl(shift).unwrap_or(0);
            if b & 0x80 == 0 {
                return Ok(v);
            }
        }
        Err(format!("a varint runs past 32 bits (byte {})", self.at))
    }
}

fn unzigzag8(v: u8) -> u8 {
    if v & 1 != 0 {
        !(v >> 1)
    } else {
        v >> 1
    }
}

fn unzigzag32(v: u32) -> u32 {
    if v & 1 != 0 {
        !(v >> 1)
    } else {
        v >> 1
    }
}

/// Mode 0: per block of elements, each byte position's deltas in groups of 16, each group by its
/// 2-bit header: all zero, 2-bit or 4-bit values (all ones: a whole byte follows), or bytes.
fn attributes(data: &[u8], count: usize, stride: usize) -> Result<Vec<u8>, String> {
    if data.first() != Some(&0xa0) {
        return Err(format!("an attribute stream starts with 0xa0, this one with {:?}", data.first()));
    }
    let tail = stride.max(32);
    if data.len() < 1 + tail {
        return Err(format!(
            "an attribute stream of stride {stride} needs {} bytes at least; this one has {}",
            1 + tail,
            data.len()
        ));
    }
    let end = data.len() - tail;
    let mut last = data[data.len() - stride..].to_vec();
    let mut r = Bytes { data: &data[..end], at: 1 };
    let mut out = vec![0u8; count * stride];
    let block_max = ((8192 / stride) & !15).min(256);
    let mut deltas = [0u8; 256];
    let mut done = 0;
    while done < count {
        let n = (count - done).min(block_max);
        let groups = n.div_ceil(16);
        for k in 0..stride {
            let headers = r.take(groups.div_ceil(4))?.to_vec();
            for g in 0..groups {
                let mode = (headers[g / 4] >> ((g % 4) * 2)) & 3;
                group(&mut r, mode, &mut deltas[g * 16..g * 16 + 16])?;
            }
            let mut v = last[k];
            for e in 0..n {
                v = v.wrapping_add(unzigzag8(deltas[e]));
                out[(done + e) * stride + k] = v;
            }
            last[k] = v;
        }
        done += n;
    }
    if r.at != end {
        return Err(format!("the attribute stream has {} bytes left over before its tail", end - r.at));
    }
    Ok(out)
}

/// One group of 16 zigzagged deltas in the given mode.
fn group(r: &mut Bytes, mode: u8, out: &mut [u8]) -> Result<(), String> {
    match mode {
        0 => out.fill(0),
        3 => out.copy_from_slice(r.take(16)?),
        _ => {
            let bits = if mode == 1 { 2 } else { 4 };
            let packed = r.take(bits * 2)?.to_vec();
            let sentinel = (1u8 << bits) - 1;
            let per_byte = 8 / bits;
            for (i, d) in out.iter_mut().enumerate() {
                let shift = 8 - bits * (i % per_byte + 1);
                let v = (packed[i / per_byte] >> shift) & sentinel;
                *d = if v == sentinel { r.byte()? } else { v };
            }
        }
    }
    Ok(())
}

/// Writes index `v` as the stride says (2 or 4 bytes, little-endian).
fn put_index(out: &mut Vec<u8>, v: u32, stride: usize) {
    if stride == 2 {
        out.extend_from_slice(&(v as u16).to_le_bytes());
    } else {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// Mode 1: one code byte per triangle, using the recent edges and vertices (FIFOs of 16), with
/// explicit indices as zigzag deltas in the data that follows the codes.
fn triangles(data: &[u8], count: usize, stride: usize) -> Result<Vec<u8>, String> {
    if data.first() != Some(&0xe1) {
        return Err(format!("a triangle stream starts with 0xe1, this one with {:?}", data.first()));
    }
    let tris = count / 3;
    if data.len() < 1 + tris + 16 {
        return Err(format!("{tris} triangles need {} bytes at least; the stream has {}", 1 + tris + 16, data.len()));
    }
    let codes = &data[1..1 + tris];
    let aux = &data[data.len() - 16..];
    let mut extra = Bytes { data: &data[1 + tris..data.len() - 16], at: 0 };
    let (mut next, mut last) = (0u32, 0u32);
    let mut edges = [(0u32, 0u32); 16];
    let mut verts = [0u32; 16];
    let (mut ei, mut vi) = (0usize, 0usize);
    let mut out = Vec::with_capacity(count * stride);
    let index = |r: &mut Bytes, last: &mut u32| -> Result<u32, String> {
        *last = last.wrapping_add(unzigzag32(r.varint()?));
        Ok(*last)
    };
    for &code in codes {
        let (hi, lo) = ((code >> 4) as usize, (code & 15) as usize);
        let (a, b, c);
        if hi < 15 {
            (a, b) = edges[(ei + 15 - hi) & 15];
            c = match lo {
                0 => {
                    next += 1;
                    next - 1
                }
                1..=12 => verts[(vi + 15 - lo) & 15],
                13 | 14 => {
                    last = if lo == 13 { last.wrapping_sub(1) } else { last.wrapping_add(1) };
                    last
                }
                _ => index(&mut extra, &mut last)?,
            };
            if lo == 0 || lo >= 13 {
                verts[vi] = c;
                vi = (vi + 1) & 15;
            }
            edges[ei] = (c, b);
            edges[(ei + 1) & 15] = (a, c);
            ei = (ei + 2) & 15;
        } else {
            let zw = if lo < 14 { aux[lo] } else { extra.byte()? };
            if lo >= 14 && zw == 0 {
                next = 0;
            }
            let (z, w) = ((zw >> 4) as usize, (zw & 15) as usize);
            a = if lo == 15 {
                index(&mut extra, &mut last)?
            } else {
                next += 1;
                next - 1
            };
            let mut pick = |x: usize, extra: &mut Bytes, last: &mut u32| -> Result<(u32, bool), String> {
                Ok(match x {
                    0 => {
                        next += 1;
                        (next - 1, true)
                    }
                    15 if lo >= 14 => (index(extra, last)?, true),
                    _ => (verts[(vi + 16 - x) & 15], false),
                })
            };
            let (bv, push_b) = pick(z, &mut extra, &mut last)?;
            let (cv, push_c) = pick(w, &mut extra, &mut last)?;
            (b, c) = (bv, cv);
            verts[vi] = a;
            vi = (vi + 1) & 15;
            for (v, push) in [(b, push_b), (c, push_c)] {
                if push {
                    verts[vi] = v;
                    vi = (vi + 1) & 15;
                }
            }
            edges[ei] = (b, a);
            edges[(ei + 1) & 15] = (c, b);
            edges[(ei + 2) & 15] = (a, c);
            ei = (ei + 3) & 15;
        }
        for v in [a, b, c] {
            put_index(&mut out, v, stride);
        }
    }
    if extra.at != extra.data.len() {
        return Err(format!("the triangle stream has {} bytes of data left over", extra.data.len() - extra.at));
    }
    Ok(out)
}

/// Mode 2: each index a varint, its low bit choosing one of two baselines, the rest a zigzag
/// delta from it.
fn indices(data: &[u8], count: usize, stride: usize) -> Result<Vec<u8>, String> {
    if data.first() != Some(&0xd1) {
        return Err(format!("an index stream starts with 0xd1, this one with {:?}", data.first()));
    }
    if data.len() < 1 + 4 {
        return Err("an index stream needs its 4-byte tail".into());
    }
    let mut r = Bytes { data: &data[..data.len() - 4], at: 1 };
    let mut last = [0u32; 2];
    let mut out = Vec::with_capacity(count.min(data.len()) * stride);
    for _ in 0..count {
        let v = r.varint()?;
        let base = (v & 1) as usize;
        let d = v >> 1;
        let delta = if d & 1 != 0 { !(d >> 1) } else { d >> 1 };
        last[base] = last[base].wrapping_add(delta);
        put_index(&mut out, last[base], stride);
    }
    Ok(out)
}

/// The filters of Appendix B, in place on decoded elements.
fn apply_filter(out: &mut [u8], stride: usize, filter: Filter) {
    match filter {
        Filter::None => {}
        Filter::Octahedral if stride == 4 => {
            for e in out.chunks_exact_mut(4) {
                let v = octahedral([e[0] as i8 as f32, e[1] as i8 as f32, e[2] as i8 as f32], 127.0);
                for k in 0..3 {
                    e[k] = v[k] as i8 as u8;
                }
            }
        }
        Filter::Octahedral => {
            for e in out.chunks_exact_mut(8) {
                let c = |k: usize| i16::from_le_bytes([e[2 * k], e[2 * k + 1]]) as f32;
                let v = octahedral([c(0), c(1), c(2)], 32767.0);
                for k in 0..3 {
                    e[2 * k..2 * k + 2].copy_from_slice(&(v[k] as i16).to_le_bytes());
                }
            }
        }
        Filter::Quaternion => {
            for e in out.chunks_exact_mut(8) {
                let c = |k: usize| i16::from_le_bytes([e[2 * k], e[2 * k + 1]]);
                let q = quaternion([c(0), c(1), c(2), c(3)]);
                for k in 0..4 {
                    e[2 * k..2 * k + 2].copy_from_slice(&q[k].to_le_bytes());
                }
            }
        }
        Filter::Exponential => {
            for e in out.chunks_exact_mut(4) {
                let v = i32::from_le_bytes([e[0], e[1], e[2], e[3]]);
                let (exponent, mantissa) = (v >> 24, (v << 8) >> 8);
                e.copy_from_slice(&libm::ldexpf(mantissa as f32, exponent).to_le_bytes());
            }
        }
    }
}

/// A unit vector from its octahedral x, y and the K-bit 1.0, as integers of `max`.
fn octahedral(input: [f32; 3], max: f32) -> [f32; 3] {
    let one = if input[2] == 0.0 { 1.0 } else { input[2] };
    let (mut x, mut y) = (input[0] / one, input[1] / one);
    let z = 1.0 - x.abs() - y.abs();
    let t = z.min(0.0);
    x -= t.copysign(x);
    y -= t.copysign(y);
    let len = (x * x + y * y + z * z).sqrt().max(f32::MIN_POSITIVE);
    [(x / len * max).round(), (y / len * max).round(), (z / len * max).round()]
}

/// A quaternion from three of its components (scaled by √2) and the index of the omitted
/// largest one in the low bits of the K-bit 1.0.
fn quaternion(input: [i16; 4]) -> [i16; 4] {
    let range = std::f32::consts::FRAC_1_SQRT_2;
    let one = (input[3] | 3) as f32;
    let [x, y, z] = [0, 1, 2].map(|k| input[k] as f32 / one * range);
    let w = (1.0 - x * x - y * y - z * z).max(0.0).sqrt();
    let max = (input[3] & 3) as usize;
    let mut out = [0i16; 4];
    for (k, v) in [(1, x), (2, y), (3, z), (0, w)] {
        out[(max + k) % 4] = (v * 32767.0).round() as i16;
    }
    out
}

#[cfg(test)]
#[path = "meshopt_tests.rs"]
mod tests;
