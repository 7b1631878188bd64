"""hpn's targets stack in layers (README, "What is where"): a library's headers and sources
include only the layers below it, so that linking them in this order is enough. inference's
public headers name no model (it links models PRIVATE: only its sources may), and nothing
in python/ or fuzz/ includes or links the tool.

    python3 tests/layering.py <source dir>     exits 1, listing each include that breaks a rule
"""
import pathlib
import re
import sys

CORE = {"", "internal"}  # hpn/<file>.h and hpn/internal/
# What each layer's public headers (include/hpn/<layer>/) may include, besides the core.
HEADERS = {
    "ode": {"ode"},
    "densities": {"densities"},
    "models": {"ode", "densities", "models"},
    "inference": {"densities", "inference"},
    "worlds": {"ode", "densities", "models", "worlds"},
    "studies": {"ode", "densities", "models", "inference", "worlds", "studies"},
}
# A layer's sources (<layer>/) may also include what they link PRIVATE.
SOURCES = {layer: allowed | ({"models"} if layer == "inference" else set()) for layer, allowed in HEADERS.items()}
SUFFIXES = {".h", ".hpp", ".cc", ".cpp", ".inc", ".ipp"}
INCLUDE = re.compile(r'^\s*#\s*include\s*[<"]([^>"]*)[>"]')


def included_layers(path):
    """(line, layer) of each hpn include; a relative path out of the folder is layer '..'."""
    for number, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
        match = INCLUDE.match(line)
        if not match:
            continue
        target = match.group(1)
        if ".." in pathlib.PurePosixPath(target).parts:
            yield number, ".."
        elif target.startswith("hpn/"):
            parts = pathlib.PurePosixPath(target).parts
            yield number, parts[1] if len(parts) > 2 else ""


def sources(folder):
    return [p for p in sorted(folder.rglob("*")) if p.suffix in SUFFIXES]


def main(root):
    broken = []
    headers = root / "include" / "hpn"
    if not (headers / "inference").is_dir():
        print(f"{root}: not hpn's source tree")
        return 1
    folders = {p.name for p in headers.iterdir() if p.is_dir()}
    if folders != set(HEADERS) | {"internal"}:
        broken.append(f"include/hpn/: folders {sorted(folders)}; layering.py knows {sorted(set(HEADERS) | {'internal'})}")
    for layer in HEADERS:
        for files, allowed in ((sources(headers / layer), HEADERS[layer]), (sources(root / layer), SOURCES[layer])):
            for path in files:
                for number, included in included_layers(path):
                    if included not in CORE and included not in allowed:
                        broken.append(f"{path.relative_to(root)}:{number}: {layer} includes {included}/")
    core = sorted(headers.glob("*.h")) + sources(headers / "internal") + sources(root / "src")
    for path in core:
        for number, included in included_layers(path):
            if included not in CORE:
                broken.append(f"{path.relative_to(root)}:{number}: the core includes {included}/")
    links = re.findall(r"target_link_libraries\(\s*hpn_inference\b([^)]*)\)", (root / "inference" / "CMakeLists.txt").read_text())
    for link in links:
        # The words after PUBLIC or INTERFACE (or before any keyword) reach inference's users.
        scope, public = "PUBLIC", set()
        for word in link.split():
            if word in ("PUBLIC", "PRIVATE", "INTERFACE"):
                scope = word
            elif scope != "PRIVATE":
                public.add(word)
        if "hpn_models" in public:
            broken.append("inference/CMakeLists.txt: hpn_inference must link hpn_models PRIVATE")
    if not links:
        broken.append("inference/CMakeLists.txt: no target_link_libraries(hpn_inference ...)")
    for folder in ("python", "fuzz"):
        for path in sorted((root / folder).rglob("*")):
            text = path.read_text(errors="replace") if path.suffix in SUFFIXES | {".txt"} else ""
            # Running the tool's executable is allowed (hpn.run); linking or including it is not.
            if re.search(r'#\s*include\s*[<"](\.\./)*tool/|target_link_libraries\([^)]*hpn_cli', text):
                broken.append(f"{path.relative_to(root)}: {folder} links or includes the tool")
    for line in broken:
        print(line)
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()))
