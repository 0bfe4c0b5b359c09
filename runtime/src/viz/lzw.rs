//! GIF's LZW compression (variable-width codes, least significant bit first), with a dense
//! dictionary: the child of code `c` by byte `b` is `table[4096 b + c]`, one array read per
//! input byte. Animation deltas are mostly long runs of the transparent index, whose codes
//! are consecutive and so neighbours in this layout; the table is kept between frames and only
//! its used entries are cleared.
//!
//! Codes start `m + 1` bits wide (`m` the minimum code size), after a clear code `2^m`; a
//! code is widened (up to 12 bits) once the next dictionary entry no longer fits, as GIF
//! decoders expect; when the dictionary reaches code 4095 a clear code restarts it. The stream
//! ends with the end code `2^m + 1`.

/// A reusable dictionary.
pub(crate) struct Lzw {
    table: Vec<u16>,
    used: Vec<u32>,
}

impl Lzw {
    pub(super) fn new() -> Lzw {
        Lzw {
            table: vec![0; 4096 * 256],
            used: Vec::with_capacity(4096),
        }
    }

    fn reset(&mut self) {
        for &i in &self.used {
            self.table[i as usize] = 0;
        }
        self.used.clear();
    }

    /// Compresses `data` (indices below `2^m`) into `out`: the byte `m`, then the code
    /// stream, as `gif::Encoder::write_lzw_pre_encoded_frame` expects.
    pub(super) fn encode(&mut self, data: &[u8], m: u8, out: &mut Vec<u8>) {
        self.reset();
        encode(self, data, m, out);
    }
}

fn encode(dict: &mut Lzw, data: &[u8], m: u8, out: &mut Vec<u8>) {
    out.push(m);
    let clear = 1u32 << m;
    let end = clear + 1;
    let mut bits = Bits { acc: 0, n: 0, out };
    let mut width = m as u32 + 1;
    let mut next = end + 1;
    bits.put(clear, width);
    let Some((&first, rest)) = data.split_first() else {
        bits.put(end, width);
        bits.flush();
        return;
    };
    let mut prefix = first as u32;
    for &c in rest {
        let slot = (c as usize) << 12 | prefix as usize;
        let child = dict.table[slot];
        if child != 0 {
            prefix = child as u32;
            continue;
        }
        bits.put(prefix, width);
        if next >= 4095 {
            bits.put(clear, width);
            dict.reset();
            width = m as u32 + 1;
            next = end + 1;
        } else {
            if next >= 1 << width && width < 12 {
                width += 1;
            }
            dict.table[slot] = next as u16;
            dict.used.push(slot as u32);
            next += 1;
        }
        prefix = c as u32;
    }
    bits.put(prefix, width);
    if next >= 1 << width && width < 12 {
        width += 1;
    }
    bits.put(end, width);
    bits.flush();
}

/// Packs codes LSB first into bytes.
struct Bits<'a> {
    acc: u64,
    n: u32,
    out: &'a mut Vec<u8>,
}

impl Bits<'_> {
    fn put(&mut self, code: u32, width: u32) {
        self.acc |= (code as u64) << self.n;
        self.n += width;
        while self.n >= 8 {
            self.out.push(self.acc as u8);
            self.acc >>= 8;
            self.n -= 8;
        }
    }

    fn flush(&mut self) {
        if self.n > 0 {
            self.out.push(self.acc as u8);
        }
        self.acc = 0;
        self.n = 0;
    }
}

#[cfg(test)]
mod tests {
    /// Proves the stream decodes (with the `gif` crate) back to the input for inputs that fill
    /// the dictionary several times (so clear codes and every code width occur): pseudo-random
    /// bytes, long runs, and a mix, at minimum code sizes 8 and 2.
    #[test]
    fn round_trips_through_the_gif_decoder() {
        let mut seed = 12345u32;
        let mut rand = move || {
            seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
            (seed >> 16) as u8
        };
        let (w, h) = (300u16, 200u16);
        let random: Vec<u8> = (0..w as usize * h as usize).map(|_| rand()).collect();
        let runs: Vec<u8> = (0..w as usize * h as usize)
            .map(|i| {
                if (i / 977) % 3 == 0 {
                    255
                } else {
                    (i / 50) as u8
                }
            })
            .collect();
        let mixed: Vec<u8> = random
            .iter()
            .zip(&runs)
            .map(|(&a, &b)| if a < 40 { a } else { b })
            .collect();
        let small: Vec<u8> = random.iter().map(|v| v & 3).collect();
        let mut lzw = super::Lzw::new();
        for (data, m) in [(random, 8), (runs, 8), (mixed, 8), (small, 2)] {
            let palette: Vec<u8> = (0..(3usize << m)).map(|i| i as u8).collect();
            let mut file = Vec::new();
            {
                let mut enc = gif::Encoder::new(&mut file, w, h, &palette).unwrap();
                let mut buffer = Vec::new();
                lzw.encode(&data, m, &mut buffer);
                let frame = gif::Frame {
                    width: w,
                    height: h,
                    buffer: buffer.into(),
                    ..gif::Frame::default()
                };
                enc.write_lzw_pre_encoded_frame(&frame).unwrap();
            }
            let mut opts = gif::DecodeOptions::new();
            opts.set_color_output(gif::ColorOutput::Indexed);
            let mut dec = opts.read_info(file.as_slice()).unwrap();
            let frame = dec.read_next_frame().unwrap().unwrap();
            assert!(frame.buffer[..] == data[..], "m = {m}: decoded differs");
        }
    }
}
