"""The shipped library loads on any x86-64 Linux with glibc 2.17 or newer (RHEL/CentOS 7,
Ubuntu 14.04, Debian 8 and later): no symbol it imports is versioned above GLIBC_2.17, and
it needs no shared library beyond glibc's own and the dynamic loader. `fmu-build` links it
with `cargo zigbuild --target x86_64-unknown-linux-gnu.2.17`; a native build against this
machine's glibc (2.34 or newer) fails the first test."""
import io
import re
import zipfile

from elftools.elf.elffile import ELFFile
from elftools.elf.dynamic import DynamicSection
from elftools.elf.gnuversions import GNUVerNeedSection

FLOOR = (2, 17)
# glibc's libraries and the loader: present on every glibc system.
GLIBC_LIBRARIES = {"libc.so.6", "libm.so.6", "libpthread.so.0", "libdl.so.2", "librt.so.1", "ld-linux-x86-64.so.2"}


def shipped_library(fmu_path) -> ELFFile:
    with zipfile.ZipFile(fmu_path) as archive:
        data = archive.read("binaries/linux64/RingPack.so")
    return ELFFile(io.BytesIO(data))


def needed_versions(elf: ELFFile) -> dict[str, set[str]]:
    """The symbol versions the library needs, by the library that must provide them."""
    needed: dict[str, set[str]] = {}
    for section in elf.iter_sections():
        if isinstance(section, GNUVerNeedSection):
            for dependency, auxiliaries in section.iter_versions():
                needed.setdefault(dependency.name, set()).update(aux.name for aux in auxiliaries)
    return needed


def glibc_version(name: str) -> tuple[int, ...]:
    match = re.fullmatch(r"GLIBC_(\d+(?:\.\d+)*)", name)
    assert match, name
    return tuple(int(part) for part in match.group(1).split("."))


def test_no_imported_symbol_needs_a_glibc_newer_than_2_17(fmu_path):
    needed = needed_versions(shipped_library(fmu_path))
    versions = {v for names in needed.values() for v in names if v.startswith("GLIBC_") and v != "GLIBC_PRIVATE"}
    assert versions, "the library imports no versioned glibc symbol: not the library expected"
    too_new = sorted((v for v in versions if glibc_version(v) > FLOOR), key=glibc_version)
    assert not too_new, f"symbols need {too_new}: the library will not load below {too_new[-1]}"
    # glibc's private interfaces change between its releases.
    assert all(v != "GLIBC_PRIVATE" for names in needed.values() for v in names), needed


def test_the_library_needs_nothing_beyond_glibc(fmu_path):
    elf = shipped_library(fmu_path)
    dynamic = next(s for s in elf.iter_sections() if isinstance(s, DynamicSection))
    libraries = {tag.needed for tag in dynamic.iter_tags() if tag.entry.d_tag == "DT_NEEDED"}
    assert libraries and libraries <= GLIBC_LIBRARIES, libraries - GLIBC_LIBRARIES

