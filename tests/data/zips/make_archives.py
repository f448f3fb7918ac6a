#!/usr/bin/env python3
"""Small robot-package archives written the way real tools write them, each with a .expected
file ("name<TAB>size<TAB>crc32hex" per file, folders omitted) for `bench check`.

usage: make_compat.py OUT_DIR        (Python 3.11 zipfile; Info-ZIP zip 3.0 if installed)
"""
import io, os, random, shutil, struct, subprocess, sys, unicodedata, zipfile, zlib

OUT = sys.argv[1] if len(sys.argv) > 1 else 'archives/compat'
os.makedirs(OUT, exist_ok=True)
rng = random.Random(42)

URDF = ('<?xml version="1.0"?>\n<robot name="two_link">\n' + ''.join(
    f'  <link name="link_{i}"><visual><geometry><mesh filename="package://robot/meshes/link_{i}.dae"/>'
    f'</geometry></visual></link>\n' for i in range(8)) + '</robot>\n').encode()
STL = b'binary stl'.ljust(80, b'\0') + struct.pack('<I', 200) + b''.join(
    struct.pack('<12fH', *[rng.uniform(-1, 1) for _ in range(12)], 0) for _ in range(200))
DAE = ('<?xml version="1.0"?>\n<COLLADA><float_array>' + ' '.join(
    f'{rng.uniform(-1, 1):.6f}' for _ in range(4000)) + '</float_array></COLLADA>\n').encode()
UMLAUT = 'robot/meshes/Gelenk_ä.stl'        # NFC
FILES = [('robot/urdf/robot.urdf', URDF), ('robot/meshes/base.stl', STL),
         ('robot/meshes/link_1.dae', DAE), (UMLAUT, STL[:3000]), ('robot/empty.txt', b'')]
DIRS = ['robot/', 'robot/urdf/', 'robot/meshes/']
DOS_TIME, DOS_DATE = (12 << 11), ((2024 - 1980) << 9) | (5 << 5) | 1


def expected(name, files):
    with open(os.path.join(OUT, name + '.expected'), 'w', encoding='utf-8') as f:
        for n, d in files:
            f.write(f'{n}\t{len(d)}\t{zlib.crc32(d):08x}\n')


def deflate(data, level=6):
    c = zlib.compressobj(level, zlib.DEFLATED, -15)
    return c.compress(data) + c.flush()


# ---------------------------------------------------------------- Python zipfile
def py(name, compression=zipfile.ZIP_DEFLATED, force_zip64=False, stream=False, dirs=True):
    """stream=True writes to a non-seekable stream: zipfile then sets flag bit 3 and writes data
    descriptors (with signature; 64-bit sizes where the entry is ZIP64)."""
    class Unseekable(io.RawIOBase):
        def __init__(self): self.buf = bytearray()
        def writable(self): return True
        def write(self, b): self.buf += b; return len(b)
    sink = Unseekable() if stream else io.BytesIO()
    with zipfile.ZipFile(sink, 'w', compression) as z:
        for d in (DIRS if dirs else []):
            z.writestr(zipfile.ZipInfo(d, (2024, 5, 1, 12, 0, 0)), b'')
        for n, data in FILES:
            info = zipfile.ZipInfo(n, (2024, 5, 1, 12, 0, 0))
            info.compress_type = compression
            with z.open(info, 'w', force_zip64=force_zip64) as f:
                f.write(data)
    out = bytes(sink.buf) if stream else sink.getvalue()
    open(os.path.join(OUT, name + '.zip'), 'wb').write(out)
    expected(name, FILES)


py('py_default')                                     # (a) deflated, no descriptors, bit 11 on 'ä'
py('py_stored', zipfile.ZIP_STORED)
py('py_force_zip64', force_zip64=True)               # (b) ZIP64 extra in local headers
py('py_stream_dd', stream=True)                      # (c) data descriptors, 32-bit
py('py_stream_dd_zip64', stream=True, force_zip64=True)  # data descriptors, 64-bit sizes


def py_many(name, count):
    """(e) More than 65535 entries: zipfile writes a ZIP64 end-of-central-directory record and
    locator, and 0xFFFF as the entry count in the classic record (files are tiny)."""
    buf = io.BytesIO()
    files = []
    with zipfile.ZipFile(buf, 'w', zipfile.ZIP_STORED) as z:
        for i in range(count):
            n, d = f'robot/meshes/m{i:05d}.stl', b'%d' % i
            z.writestr(zipfile.ZipInfo(n, (2024, 5, 1, 12, 0, 0)), d)
            files.append((n, d))
    open(os.path.join(OUT, name + '.zip'), 'wb').write(buf.getvalue())
    expected(name, files)


py_many('py_65536_entries', 65536)


# ---------------------------------------------------------------- raw writer (emulations)
def raw_zip(name, entries, *, made_by, need=20, flags=0, dd=None, local_sizes='real',
            local_extra=lambda e: b'', central_extra=lambda e: b'', ext_attr=lambda e: 0,
            zip64_central=False, zip64_eocd=None, method_for=lambda e: 8, expect=None):
    """entries: list of (name_bytes, data, is_dir). dd: None | 'sig32' | 'nosig32' | 'sig64'.
    local_sizes: 'real' | 'zero' | 'usize' (crc and csize 0, usize real) | 'ffff'.
    zip64_central: all three CD fields 0xFFFFFFFF, values in a 0x0001 extra (usize, csize, offset).
    zip64_eocd: None | 'ffff' (classic EOCD fields maxed) | 'real' (classic EOCD fields real too)."""
    out, cd = bytearray(), bytearray()
    for e in entries:
        nb, data, is_dir = e
        m = 0 if is_dir else method_for(e)
        packed = data if m == 0 else deflate(data) if m == 8 else zlib.compress(data, 0)[2:-4]
        crc, cs, us = zlib.crc32(data), len(packed), len(data)
        off = len(out)
        lx = local_extra(e)
        lcrc, lcs, lus = {'real': (crc, cs, us), 'zero': (0, 0, 0), 'usize': (0, 0, us),
                          'ffff': (0, 0xFFFFFFFF, 0xFFFFFFFF)}[local_sizes]
        if local_sizes == 'ffff':
            lx = struct.pack('<HHQQ', 1, 16, 0 if dd else us, 0 if dd else cs) + lx
            lcrc = 0 if dd else crc
        out += struct.pack('<IHHHHHIIIHH', 0x04034b50, need, flags, m, DOS_TIME, DOS_DATE,
                           lcrc, lcs, lus, len(nb), len(lx)) + nb + lx + packed
        if dd == 'sig32': out += struct.pack('<IIII', 0x08074b50, crc, cs, us)
        if dd == 'nosig32': out += struct.pack('<III', crc, cs, us)
        if dd == 'sig64': out += struct.pack('<IIQQ', 0x08074b50, crc, cs, us)
        cx = central_extra(e)
        ccs, cus, coff = cs, us, off
        if zip64_central:
            cx = struct.pack('<HHQQQ', 1, 24, us, cs, off) + cx
            ccs = cus = coff = 0xFFFFFFFF
        cd += struct.pack('<IHHHHHHIIIHHHHHII', 0x02014b50, made_by, need, flags, m, DOS_TIME,
                          DOS_DATE, crc, ccs, cus, len(nb), len(cx), 0, 0, 0, ext_attr(e), coff) + nb + cx
    start = len(out)
    out += cd
    n = len(entries)
    if zip64_eocd:
        rec = len(out)
        out += struct.pack('<IQHHIIQQQQ', 0x06064b50, 44, made_by, 45, 0, 0, n, n, len(cd), start)
        out += struct.pack('<IIQI', 0x07064b50, 0, rec, 1)
    if zip64_eocd == 'ffff':
        out += struct.pack('<IHHHHIIH', 0x06054b50, 0, 0, 0xFFFF, 0xFFFF, 0xFFFFFFFF, 0xFFFFFFFF, 0)
    else:
        out += struct.pack('<IHHHHIIH', 0x06054b50, 0, 0, n, n, len(cd), start, 0)
    open(os.path.join(OUT, name + '.zip'), 'wb').write(bytes(out))
    expected(name, expect if expect is not None else
             [(nb.decode('utf-8'), d) for nb, d, is_dir in entries if not is_dir])


def tree(encode):
    return [(encode(d), b'', True) for d in DIRS] + [(encode(n), d, False) for n, d in FILES]


utf8 = lambda s: s.encode('utf-8')

# (c) macOS Finder "Compress" / `ditto -c -k --sequesterRsrc --keepParent robot robot.zip`:
# streamed entries (flag bit 3, crc and sizes 0 in the local header, data descriptor with
# signature and 32-bit sizes), made by Unix 2.1, Info-ZIP old-Unix 'UX' extra (12 bytes local:
# atime, mtime, uid, gid; 8 bytes central: atime, mtime), names in UTF-8 decomposed (NFD)
# WITHOUT flag bit 11, and a __MACOSX/ folder of AppleDouble '._name' files.
APPLEDOUBLE = (struct.pack('>II', 0x00051607, 0x00020000) + b'Mac OS X        ' + struct.pack('>H', 2)
               + struct.pack('>III', 9, 50, 3698) + struct.pack('>III', 2, 3748, 286)).ljust(4096, b'\0')
nfd = lambda s: unicodedata.normalize('NFD', s).encode('utf-8')
mac = tree(nfd) + [(b'__MACOSX/', b'', True), (b'__MACOSX/robot/', b'', True),
                   (b'__MACOSX/robot/meshes/', b'', True)] + [
    (nfd('__MACOSX/' + os.path.dirname(n) + '/._' + os.path.basename(n)), APPLEDOUBLE, False)
    for n, _ in FILES]
raw_zip('macos_ditto_emul', mac, made_by=0x0315, flags=0x0008, dd='sig32', local_sizes='zero',
        local_extra=lambda e: struct.pack('<HHIIHH', 0x5855, 12, 0x66300000, 0x66300000, 501, 20),
        central_extra=lambda e: struct.pack('<HHII', 0x5855, 8, 0x66300000, 0x66300000),
        ext_attr=lambda e: ((0o40755 if e[2] else 0o100644) << 16),
        expect=[(nb.decode('utf-8'), d) for nb, d, is_dir in mac if not is_dir])

# (f) Windows Explorer "Send to > Compressed (zipped) folder": flag bit 3 with data descriptors
# (local header: crc and compressed size 0, uncompressed size set), made by MS-DOS 2.0, DOS
# attributes, names in the OEM code page (CP437 on en-US) without flag bit 11, folder entries.
win = tree(lambda s: s.encode('cp437'))
raw_zip('windows_explorer_emul', win, made_by=0x0014, flags=0x0008, dd='sig32', local_sizes='usize',
        ext_attr=lambda e: 0x10 if e[2] else 0x20, expect=FILES)
# Windows 7/8-era reports (libarchive#489) say Explorer also adds an Info-ZIP Unicode Path extra
# field (0x7075: version 1, CRC-32 of the header name, UTF-8 name) to non-ASCII names; a name with
# characters outside the OEM code page then has only that field to carry it ('?' in the header).
def unicode_path(e):
    nb = e[0]
    real = {n.encode('cp437', 'replace'): n for n, _ in FILES + [(d, b'') for d in DIRS]}.get(nb)
    real = real or WIN_CJK.get(nb)
    if real is None or real.isascii(): return b''
    u = real.encode('utf-8')
    return struct.pack('<HHBI', 0x7075, 5 + len(u), 1, zlib.crc32(nb)) + u
WIN_CJK = {'robot/meshes/関節.stl'.encode('cp437', 'replace'): 'robot/meshes/関節.stl'}
win_up = win + [('robot/meshes/関節.stl'.encode('cp437', 'replace'), STL[:1000], False)]
raw_zip('windows_explorer_unicode_path_emul', win_up, made_by=0x0014, flags=0x0008, dd='sig32',
        local_sizes='usize', ext_attr=lambda e: 0x10 if e[2] else 0x20,
        local_extra=unicode_path, central_extra=unicode_path,
        expect=FILES + [('robot/meshes/関節.stl', STL[:1000])])
# Same, without the data descriptor signature (APPNOTE 4.3.9.3 allows it; older writers).
raw_zip('dd_nosig_emul', tree(utf8), made_by=0x0314, flags=0x0808, dd='nosig32', local_sizes='zero',
        expect=FILES)
# Windows Explorer uses Deflate64 (method 9) for large files; a small stand-in (stored deflate
# blocks are valid Deflate64) shows what each reader says about method 9.
raw_zip('deflate64_method9_emul', tree(utf8), made_by=0x0014, flags=0x0800,
        method_for=lambda e: 9, expect=FILES)

# (e) ZIP64 structures on small files, as streaming/ZIP64-always writers emit them:
# every central-directory size/offset 0xFFFFFFFF with a 0x0001 extra of (usize, csize, offset),
# a ZIP64 EOCD record + locator, and the classic EOCD fields 0xFFFF / 0xFFFFFFFF.
raw_zip('zip64_full_emul', tree(utf8), made_by=0x032d, need=45, flags=0x0808, dd='sig64',
        local_sizes='ffff', zip64_central=True, zip64_eocd='ffff', expect=FILES)
# ZIP64 EOCD record + locator present, but the classic EOCD holds the real values.
raw_zip('zip64_eocd_real_classic_emul', tree(utf8), made_by=0x032d, need=45, flags=0x0800,
        zip64_eocd='real', expect=FILES)

# ---------------------------------------------------------------- Info-ZIP zip 3.0
src = os.path.join(OUT, 'src')
shutil.rmtree(src, ignore_errors=True)
for n, d in FILES:
    p = os.path.join(src, n)
    os.makedirs(os.path.dirname(p), exist_ok=True)
    open(p, 'wb').write(d)
if shutil.which('zip'):
    env = dict(os.environ, LC_ALL='C.UTF-8')
    def iz(name, shell, files=FILES):
        path = os.path.abspath(os.path.join(OUT, name + '.zip'))
        if os.path.exists(path): os.remove(path)
        subprocess.run(shell.format(out=path), shell=True, cwd=src, env=env, check=True,
                       stdout=subprocess.DEVNULL)
        expected(name, files)
    iz('infozip_default', 'zip -q -r {out} robot')                 # (d)
    iz('infozip_fz', 'zip -q -r -fz {out} robot')                  # (d)(e) forced ZIP64
    iz('infozip_to_pipe', 'zip -q -r - robot | cat > {out}')       # streamed output: descriptors
    iz('infozip_stdin', 'cat robot/meshes/base.stl | zip -q - - > {out}', [('-', STL)])  # (d)
    # The same through pipes on both sides (stdout not seekable): now flag bit 3 and data descriptors too.
    iz('infozip_stdin_pipe', 'cat robot/meshes/base.stl | zip -q - - | cat > {out}', [('-', STL)])
    iz('infozip_stdin_fz', 'cat robot/meshes/base.stl | zip -q -fz - - > {out}', [('-', STL)])
else:
    print('zip not installed: Info-ZIP archives skipped')
print('wrote', sorted(f for f in os.listdir(OUT) if f.endswith('.zip')))
