"""An independent reference renderer for scene files: Mesa's software Vulkan driver (lavapipe)
running the scene's HLSL as compiled by glslang's HLSL front end.

None of hlslpy's compiler or pipeline runs here: only the ``Scene`` (whose bytes both renderers
upload) and the DXGI format table.  Differences between this image and hlslpy's therefore point
at one of the two implementations, which is what the differential tests are for.

How D3D11 conventions are kept on Vulkan:

* NDC y up / window y down: the viewport is given with a negative height (VK_KHR_maintenance1,
  core in 1.1), so window y = TopLeftY + (1 - y_ndc)/2 * Height exactly as in D3D11, and the
  framebuffer keeps D3D's orientation (row 0 at the top), so clockwise-on-screen is Vulkan's
  VK_FRONT_FACE_CLOCKWISE and the top-left fill rule is the same rule.  lavapipe snaps vertices to
  8 subpixel bits, as D3D11's 16.8 fixed point does.
* Lines use VK_EXT_line_rasterization's Bresenham mode, which Vulkan defines as the diamond-exit
  rule of D3D11 aliased lines.
* Stage linking is by semantic: glslang numbers varyings in declaration order, so the SPIR-V of
  each stage is reflected (``-fhlsl_functionality1`` keeps every semantic as a UserSemantic
  decoration) and the Location of each PS/GS input is rewritten to that of the previous stage's
  output with the same semantic.  Vertex attributes are bound to VS inputs by semantic too.
* cbuffer layout follows HLSL packing (``--hlsl-offsets``); SV_Position.w in the PS is the clip
  w (``--hlsl-dx-position-w``); registers b#, t#, s# become bindings # , 16 + #, 160 + # of set 0
  (``--hlsl-iomap`` with shifts).
* mirror_once is VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE and the border colour a custom
  one (VK_EXT_custom_border_color); MinLOD below 0 is the same as 0 in both APIs.
* lavapipe's LOD is computed per pixel (``GALLIVM_PERF=no_quad_lod``), as hlslpy does, instead
  of once per quad.
* The steps of a scene run in one command buffer in order, a global memory barrier between
  them, as D3D11's immediate context makes them appear to run; every image stays in
  VK_IMAGE_LAYOUT_GENERAL and each draw has its own render pass that loads and stores its
  attachments.  Frame targets and resources start with vkCmdClear*Image of their clear values.
* Layered rendering: a draw's render-target and depth views cover the view's slices
  (VK_IMAGE_VIEW_TYPE_2D_ARRAY, a framebuffer of that many layers); SV_RenderTargetArrayIndex is
  glslang's gl_Layer.  Cube resources are VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT images seen
  through VK_IMAGE_VIEW_TYPE_CUBE; both APIs use the same face order and orientation.
* Stencil: D3D11_STENCIL_OP_x is VK_STENCIL_OP_x + 1 and D3D11's one pair of masks and one
  StencilRef apply to both faces.  A depth texture read by a shader is sampled through its
  depth aspect, with a compare-enabled sampler for SampleCmp.
* UAVs: u# becomes binding 200 + # (``--suavb``), storage images and storage buffers; glslang's
  hidden counter of a structured buffer (``name@count``) is moved to binding 300 + # and
  pUAVInitialCounts is a vkCmdFillBuffer of it.  Compute shaders run with
  vkCmdDispatch.  Neither API orders a pixel shader's UAV accesses (atomics included) across
  invocations (D3D11.3 only does for rasterizer-ordered views); hlslpy applies them in
  rasterization order, lavapipe in whatever order its threads run.  Scenes therefore compare
  only what both specs define regardless of that order: the resolved image of a linked-list
  OIT, not its node buffer.

Known differences from D3D11 that this reference keeps (measured against hlslpy, see
test_vs_hlslpy.py): SV_VertexID/SV_InstanceID include start_vertex/base_vertex/start_instance
(Vulkan's VertexIndex/InstanceIndex do; the scenes keep those 0); the LOD uses Vulkan's
max(|dx|, |dy|) footprint instead of D3D's ideal Jacobian, and an approximate log2, so
trilinear weights differ by a few percent; float -> UNORM8 rounds ties to even (a clear colour
of 0.3 stores 76, D3D11's round-half-up 77: within the +-1 the comparisons allow); attributes
along a line are interpolated at the major-axis parameter, not at the pixel centre's projection;
unbound vertex attributes read (0, 0, 0, 1) rather than 0.
"""

from __future__ import annotations

import os
import shutil
import struct
import subprocess
import tempfile
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import numpy as np

from hlslpy.pipeline.formats import Format
from hlslpy.pipeline.ia import PrimitiveTopology
from hlslpy.pipeline.states import (
    Blend,
    BlendOp,
    CullMode,
    DepthWriteMask,
    FillMode,
    FilterType,
    SamplerDesc,
    TextureAddressMode,
)
from hlslpy.scene import DispatchSpec, DrawSpec, Scene, ShaderSpec

__all__ = ["INSTALL_HINT", "LavapipeError", "RenderResult", "compile_hlsl", "missing",
           "render", "render_result"]

INSTALL_HINT = ("apt-get install glslang-tools mesa-vulkan-drivers libvulkan1 && "
                "pip install vulkan")

_LVP_ICD = Path("/usr/share/vulkan/icd.d/lvp_icd.x86_64.json")
_TEXTURE_SHIFT = 16
_SAMPLER_SHIFT = 160
_UAV_SHIFT = 200
_COUNTER_SHIFT = 300


class LavapipeError(RuntimeError):
    """The reference cannot render a scene (a glslang error, an unsupported feature)."""


@dataclass(frozen=True)
class RenderResult:
    """What a scene leaves behind: each render target as float32 (H, W, 4), decoded from its
    format the way a shader would read it, the depth buffer as float32 (H, W) (or None), and
    each of the scene's outputs shaped as hlslpy.scene.read_output shapes it."""

    targets: tuple[np.ndarray, ...]
    depth: np.ndarray | None
    outputs: dict[str, np.ndarray] = field(default_factory=dict)


# --------------------------------------------------------------------------------------------
# availability


def missing() -> str | None:
    """Why the reference cannot run here (None when it can)."""
    if shutil.which("glslangValidator") is None:
        return "glslangValidator not found"
    try:
        _device()
    except ImportError:
        return "the Python package 'vulkan' is not installed"
    except OSError as exc:
        return f"the Vulkan loader cannot be loaded ({exc})"
    except LavapipeError as exc:
        return str(exc)
    return None


# --------------------------------------------------------------------------------------------
# HLSL -> SPIR-V


def compile_hlsl(shader: ShaderSpec, defines: tuple[tuple[str, str], ...] = ()) -> bytes:
    """SPIR-V for one scene shader, compiled by glslang with D3D conventions."""
    return _compile(shader.source, shader.entry, shader.stage, defines,
                    str(shader.path.parent) if shader.path is not None else "")


@cache
def _compile(source: str, entry: str, stage: str, defines: tuple[tuple[str, str], ...],
             include_dir: str) -> bytes:
    vk_stage = {"vs": "vert", "ps": "frag", "gs": "geom", "cs": "comp"}[stage]
    with tempfile.TemporaryDirectory(prefix="hlslpy-vkref-") as tmp:
        src = Path(tmp) / f"shader.{vk_stage}.hlsl"
        src.write_text(source, encoding="utf-8")
        out = Path(tmp) / "shader.spv"
        cmd = ["glslangValidator", "-D", "-V", "-e", entry, "-S", vk_stage, "--hlsl-offsets",
               "--hlsl-dx-position-w", "--hlsl-iomap", "--auto-map-bindings",
               "-fhlsl_functionality1", "--stb", str(_TEXTURE_SHIFT), "--ssb",
               str(_SAMPLER_SHIFT), "--suavb", str(_UAV_SHIFT), "-o", str(out)]
        if include_dir:
            cmd.append(f"-I{include_dir}")
        cmd += [f"-D{name}={value}" for name, value in defines]
        cmd.append(str(src))
        proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
        if proc.returncode < 0:
            raise LavapipeError(f"glslang crashed (signal {-proc.returncode}) compiling the "
                                f"{stage} shader ({entry})")
        if proc.returncode != 0:
            raise LavapipeError(f"glslang cannot compile the {stage} shader ({entry}):\n"
                                f"{proc.stdout}{proc.stderr}")
        return out.read_bytes()


# --------------------------------------------------------------------------------------------
# SPIR-V reflection and patching (just what linking by semantic needs)

_OP_NAME, _OP_EXTENSION, _OP_ENTRY_POINT = 5, 10, 15
_OP_TYPE_IMAGE, _OP_TYPE_SAMPLER, _OP_TYPE_ARRAY, _OP_TYPE_POINTER = 25, 26, 28, 32
_OP_VARIABLE, _OP_DECORATE, _OP_DECORATE_STRING = 59, 71, 5632
_DEC_BUILTIN, _DEC_LOCATION, _DEC_BINDING, _DEC_SET, _DEC_SEMANTIC = 11, 30, 33, 34, 5635
_DEC_BUFFER_BLOCK = 3
_SC_UNIFORM_CONSTANT, _SC_INPUT, _SC_UNIFORM, _SC_OUTPUT = 0, 1, 2, 3
_SC_STORAGE_BUFFER = 12


def _string(words: list[int]) -> str:
    raw = struct.pack(f"<{len(words)}I", *words)
    return raw.split(b"\0", 1)[0].decode()


def _split_semantic(sem: str) -> tuple[str, int]:
    name = sem.upper().rstrip("0123456789")
    digits = sem[len(name):]
    return name, int(digits) if digits else 0


@dataclass
class _Module:
    """A SPIR-V module with the reflection the pipeline needs."""

    words: list[int]
    entry: str
    inputs: dict[tuple[str, int], int]           # semantic -> word index of its Location literal
    outputs: dict[tuple[str, int], int]
    resources: dict[int, int]                    # binding -> VkDescriptorType

    def location(self, word_index: int) -> int:
        return self.words[word_index]

    def code(self) -> bytes:
        return struct.pack(f"<{len(self.words)}I", *self.words)


def _reflect(spirv: bytes) -> _Module:
    words = list(struct.unpack(f"<{len(spirv) // 4}I", spirv))
    i = 5
    entry = "main"
    loc_word: dict[int, int] = {}
    semantic: dict[int, str] = {}
    builtin: set[int] = set()
    binding: dict[int, int] = {}
    binding_word: dict[int, int] = {}
    names: dict[int, str] = {}
    buffer_blocks: set[int] = set()
    var_class: dict[int, tuple[int, int]] = {}        # var id -> (storage class, pointer type)
    pointee: dict[int, int] = {}
    kinds: dict[int, str] = {}
    array_of: dict[int, int] = {}
    keep: list[int] = []
    while i < len(words):
        count, op = words[i] >> 16, words[i] & 0xFFFF
        ins = words[i:i + count]
        drop = False
        if op == _OP_ENTRY_POINT:
            entry = _string(ins[3:])
        elif op == _OP_NAME:
            names[ins[1]] = _string(ins[2:])
        elif op == _OP_EXTENSION and _string(ins[1:]) == "SPV_GOOGLE_hlsl_functionality1":
            drop = True
        elif op == _OP_DECORATE:
            target, dec = ins[1], ins[2]
            if dec == _DEC_LOCATION:
                loc_word[target] = i + 3
            elif dec == _DEC_BUILTIN:
                builtin.add(target)
            elif dec == _DEC_BINDING:
                binding[target] = ins[3]
                binding_word[target] = i + 3
            elif dec == _DEC_BUFFER_BLOCK:
                buffer_blocks.add(target)
        elif op == _OP_DECORATE_STRING:
            if ins[2] == _DEC_SEMANTIC:
                semantic[ins[1]] = _string(ins[3:])
            drop = True                                  # the extension goes, so do these
        elif op == _OP_TYPE_POINTER:
            pointee[ins[1]] = ins[3]
        elif op == _OP_TYPE_IMAGE:
            kinds[ins[1]] = "storage_image" if ins[7] == 2 else "sampled_image"
        elif op == _OP_TYPE_SAMPLER:
            kinds[ins[1]] = "sampler"
        elif op == _OP_TYPE_ARRAY:
            array_of[ins[1]] = ins[2]
        elif op == _OP_VARIABLE:
            var_class[ins[2]] = (ins[3], ins[1])
        if not drop:
            keep.append(i)
        i += count
    # Rebuild without the dropped instructions; Location word indices shift accordingly.
    new_words = words[:5]
    remap: dict[int, int] = {}
    for start in keep:
        count = words[start] >> 16
        for k in range(count):
            remap[start + k] = len(new_words) + k
        new_words.extend(words[start:start + count])
    inputs: dict[tuple[str, int], int] = {}
    outputs: dict[tuple[str, int], int] = {}
    resources: dict[int, int] = {}
    by_name = {names.get(v): b for v, b in binding.items()}
    for var, (sc, ptr) in var_class.items():
        if sc in (_SC_INPUT, _SC_OUTPUT) and var in loc_word and var not in builtin:
            key = _split_semantic(semantic.get(var, f"__LOCATION{words[loc_word[var]]}"))
            (inputs if sc == _SC_INPUT else outputs)[key] = remap[loc_word[var]]
        elif sc in (_SC_UNIFORM, _SC_UNIFORM_CONSTANT, _SC_STORAGE_BUFFER) and var in binding:
            t = pointee.get(ptr, 0)
            t = array_of.get(t, t)
            if sc == _SC_STORAGE_BUFFER or (sc == _SC_UNIFORM and t in buffer_blocks):
                kind = "storage_buffer"
            else:
                kind = "uniform_buffer" if sc == _SC_UNIFORM else kinds.get(t, "")
            b = binding[var]
            name = names.get(var, "")
            if name.endswith("@count"):
                # glslang's hidden counter of an RW/Append/ConsumeStructuredBuffer gets an
                # automatic binding; move it to _COUNTER_SHIFT + the buffer's u# register
                owner = by_name.get(name.removesuffix("@count"))
                if owner is None:
                    raise LavapipeError(f"counter {name} without its buffer")
                b = _COUNTER_SHIFT + owner - _UAV_SHIFT
                new_words[remap[binding_word[var]]] = b
            resources[b] = _descriptor_type(kind)
    return _Module(new_words, entry, inputs, outputs, resources)


def _descriptor_type(kind: str) -> int:
    vk = _vk()
    table = {"uniform_buffer": vk.VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER,
             "sampled_image": vk.VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE,
             "sampler": vk.VK_DESCRIPTOR_TYPE_SAMPLER,
             "storage_image": vk.VK_DESCRIPTOR_TYPE_STORAGE_IMAGE,
             "storage_buffer": vk.VK_DESCRIPTOR_TYPE_STORAGE_BUFFER}
    if kind not in table:
        raise LavapipeError(f"shader resource kind {kind or 'unknown'!r} is not supported by the "
                            "reference (cbuffers, textures, samplers, RW textures and "
                            "structured buffers are)")
    return table[kind]


def _link(producer: _Module, consumer: _Module, what: str) -> None:
    """Give each consumer input the Location of the producer output with its semantic."""
    for key, word in consumer.inputs.items():
        if key not in producer.outputs:
            name = f"{key[0]}{key[1]}"
            raise LavapipeError(f"{what}: input {name} is not written by the previous stage")
        consumer.words[word] = producer.location(producer.outputs[key])


# --------------------------------------------------------------------------------------------
# the Vulkan device (one per process)


def _vk() -> Any:
    import vulkan

    return vulkan


@dataclass
class _Device:
    instance: Any
    physical: Any
    device: Any
    queue: Any
    pool: Any
    memory_types: list[int]


@cache
def _device() -> _Device:
    if _LVP_ICD.is_file():
        os.environ.setdefault("VK_DRIVER_FILES", str(_LVP_ICD))
        os.environ.setdefault("VK_ICD_FILENAMES", str(_LVP_ICD))
    os.environ.setdefault("GALLIVM_PERF", "no_quad_lod")
    os.environ.setdefault("LP_NUM_THREADS", "0")
    vk = _vk()
    app = vk.VkApplicationInfo(pApplicationName="hlslpy-vulkan-ref", applicationVersion=1,
                               pEngineName="hlslpy", engineVersion=1,
                               apiVersion=vk.VK_MAKE_VERSION(1, 1, 0))
    try:
        instance = vk.vkCreateInstance(vk.VkInstanceCreateInfo(pApplicationInfo=app), None)
    except vk.VkError as exc:
        raise LavapipeError(f"no Vulkan instance ({type(exc).__name__}); is "
                            "mesa-vulkan-drivers installed?") from None
    physical = None
    for dev in vk.vkEnumeratePhysicalDevices(instance):
        props = vk.vkGetPhysicalDeviceProperties(dev)
        if "llvmpipe" in str(props.deviceName):
            physical = dev
            break
    if physical is None:
        raise LavapipeError("no lavapipe (llvmpipe) Vulkan device; install mesa-vulkan-drivers")
    families = vk.vkGetPhysicalDeviceQueueFamilyProperties(physical)
    family = next(i for i, f in enumerate(families) if f.queueFlags & vk.VK_QUEUE_GRAPHICS_BIT)
    line_features = vk.VkPhysicalDeviceLineRasterizationFeaturesEXT(bresenhamLines=vk.VK_TRUE)
    border_features = vk.VkPhysicalDeviceCustomBorderColorFeaturesEXT(
        pNext=line_features, customBorderColors=vk.VK_TRUE,
        customBorderColorWithoutFormat=vk.VK_TRUE)
    features = vk.VkPhysicalDeviceFeatures(
        geometryShader=vk.VK_TRUE, fillModeNonSolid=vk.VK_TRUE, samplerAnisotropy=vk.VK_TRUE,
        independentBlend=vk.VK_TRUE, depthClamp=vk.VK_TRUE, depthBiasClamp=vk.VK_TRUE)
    extensions = ["VK_EXT_line_rasterization", "VK_EXT_custom_border_color",
                  "VK_KHR_sampler_mirror_clamp_to_edge"]
    queue_info = vk.VkDeviceQueueCreateInfo(queueFamilyIndex=family, queueCount=1,
                                            pQueuePriorities=[1.0])
    device = vk.vkCreateDevice(physical, vk.VkDeviceCreateInfo(
        pNext=border_features, pQueueCreateInfos=[queue_info],
        ppEnabledExtensionNames=extensions, pEnabledFeatures=features), None)
    queue = vk.vkGetDeviceQueue(device, family, 0)
    pool = vk.vkCreateCommandPool(device, vk.VkCommandPoolCreateInfo(
        queueFamilyIndex=family, flags=vk.VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT), None)
    mem = vk.vkGetPhysicalDeviceMemoryProperties(physical)
    types = [mem.memoryTypes[i].propertyFlags for i in range(mem.memoryTypeCount)]
    return _Device(instance, physical, device, queue, pool, types)


# --------------------------------------------------------------------------------------------
# tables: DXGI/D3D11 -> Vulkan


def _vk_format(fmt: Format) -> int:
    vk = _vk()
    name = fmt.dxgi_name
    special = {"D32_FLOAT": "D32_SFLOAT", "D16_UNORM": "D16_UNORM",
               "D24_UNORM_S8_UINT": "D24_UNORM_S8_UINT", "R8G8B8A8_UNORM_SRGB": "R8G8B8A8_SRGB",
               "R10G10B10A2_UNORM": "A2B10G10R10_UNORM_PACK32",
               "R10G10B10A2_UINT": "A2B10G10R10_UINT_PACK32"}
    if name in special:
        return getattr(vk, f"VK_FORMAT_{special[name]}")
    chans, kind = name.rsplit("_", 1)
    kind = {"FLOAT": "SFLOAT", "SINT": "SINT", "UINT": "UINT", "UNORM": "UNORM",
            "SNORM": "SNORM"}[kind]
    return getattr(vk, f"VK_FORMAT_{chans}_{kind}")


def _blend_factor(b: Blend) -> int:
    vk = _vk()
    table = {Blend.ZERO: "ZERO", Blend.ONE: "ONE", Blend.SRC_COLOR: "SRC_COLOR",
             Blend.INV_SRC_COLOR: "ONE_MINUS_SRC_COLOR", Blend.SRC_ALPHA: "SRC_ALPHA",
             Blend.INV_SRC_ALPHA: "ONE_MINUS_SRC_ALPHA", Blend.DEST_ALPHA: "DST_ALPHA",
             Blend.INV_DEST_ALPHA: "ONE_MINUS_DST_ALPHA", Blend.DEST_COLOR: "DST_COLOR",
             Blend.INV_DEST_COLOR: "ONE_MINUS_DST_COLOR",
             Blend.SRC_ALPHA_SAT: "SRC_ALPHA_SATURATE", Blend.BLEND_FACTOR: "CONSTANT_COLOR",
             Blend.INV_BLEND_FACTOR: "ONE_MINUS_CONSTANT_COLOR"}
    return getattr(vk, f"VK_BLEND_FACTOR_{table[b]}")


def _blend_op(op: BlendOp) -> int:
    vk = _vk()
    return getattr(vk, {BlendOp.ADD: "VK_BLEND_OP_ADD", BlendOp.SUBTRACT: "VK_BLEND_OP_SUBTRACT",
                        BlendOp.REV_SUBTRACT: "VK_BLEND_OP_REVERSE_SUBTRACT",
                        BlendOp.MIN: "VK_BLEND_OP_MIN", BlendOp.MAX: "VK_BLEND_OP_MAX"}[op])


def _topology(t: PrimitiveTopology) -> int:
    vk = _vk()
    name = {"POINTLIST": "POINT_LIST", "LINELIST": "LINE_LIST", "LINESTRIP": "LINE_STRIP",
            "TRIANGLELIST": "TRIANGLE_LIST", "TRIANGLESTRIP": "TRIANGLE_STRIP",
            "LINELIST_ADJ": "LINE_LIST_WITH_ADJACENCY",
            "LINESTRIP_ADJ": "LINE_STRIP_WITH_ADJACENCY",
            "TRIANGLELIST_ADJ": "TRIANGLE_LIST_WITH_ADJACENCY",
            "TRIANGLESTRIP_ADJ": "TRIANGLE_STRIP_WITH_ADJACENCY"}[t.name]
    return getattr(vk, f"VK_PRIMITIVE_TOPOLOGY_{name}")


def _address(mode: TextureAddressMode) -> int:
    vk = _vk()
    return {TextureAddressMode.WRAP: vk.VK_SAMPLER_ADDRESS_MODE_REPEAT,
            TextureAddressMode.MIRROR: vk.VK_SAMPLER_ADDRESS_MODE_MIRRORED_REPEAT,
            TextureAddressMode.CLAMP: vk.VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
            TextureAddressMode.BORDER: vk.VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_BORDER,
            TextureAddressMode.MIRROR_ONCE: vk.VK_SAMPLER_ADDRESS_MODE_MIRROR_CLAMP_TO_EDGE}[mode]


def _decode_target(fmt: Format, raw: np.ndarray, h: int, w: int) -> np.ndarray:
    """Render-target bytes -> float32 (H, W, 4), the D3D11 conversion rules (3.2.3)."""
    if fmt in (Format.R8G8B8A8_UNORM, Format.B8G8R8A8_UNORM, Format.R8G8B8A8_UNORM_SRGB):
        codes = raw.reshape(h, w, 4).astype(np.float64)
        if fmt is Format.B8G8R8A8_UNORM:
            codes = codes[..., [2, 1, 0, 3]]
        out = codes / 255.0
        if fmt is Format.R8G8B8A8_UNORM_SRGB:
            c = out[..., :3]
            out[..., :3] = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
        return out.astype(np.float32)
    if fmt is Format.R16G16B16A16_FLOAT:
        return raw.view("<f2").reshape(h, w, 4).astype(np.float32)
    return raw.view("<f4").reshape(h, w, 4).copy()


# --------------------------------------------------------------------------------------------
# one frame


class _Frame:
    """Every Vulkan object a render creates, destroyed together afterwards."""

    def __init__(self, dev: _Device) -> None:
        self.dev = dev
        self.vk = _vk()
        self.owned: list[tuple[Any, Any]] = []
        self.keep: list[Any] = []

    def own(self, destroy: Any, obj: Any) -> Any:
        self.owned.append((destroy, obj))
        return obj

    def close(self) -> None:
        for destroy, obj in reversed(self.owned):
            destroy(self.dev.device, obj, None)
        self.owned.clear()

    # memory ----------------------------------------------------------------------------------

    def _memory(self, requirements: Any, host: bool) -> Any:
        vk = self.vk
        want = (vk.VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | vk.VK_MEMORY_PROPERTY_HOST_COHERENT_BIT
                if host else 0)
        for i, flags in enumerate(self.dev.memory_types):
            if requirements.memoryTypeBits & (1 << i) and flags & want == want:
                info = vk.VkMemoryAllocateInfo(allocationSize=requirements.size, memoryTypeIndex=i)
                return self.own(vk.vkFreeMemory, vk.vkAllocateMemory(self.dev.device, info, None))
        raise LavapipeError("no suitable Vulkan memory type")

    def buffer(self, size: int, usage: int, data: bytes | None = None) -> tuple[Any, Any]:
        vk = self.vk
        d = self.dev.device
        buf = self.own(vk.vkDestroyBuffer, vk.vkCreateBuffer(d, vk.VkBufferCreateInfo(
            size=max(size, 16), usage=usage, sharingMode=vk.VK_SHARING_MODE_EXCLUSIVE), None))
        mem = self._memory(vk.vkGetBufferMemoryRequirements(d, buf), host=True)
        vk.vkBindBufferMemory(d, buf, mem, 0)
        if data:
            mapped = vk.vkMapMemory(d, mem, 0, len(data), 0)
            vk.ffi.memmove(mapped, data, len(data))
            vk.vkUnmapMemory(d, mem)
        return buf, mem

    def read(self, mem: Any, size: int) -> np.ndarray:
        vk = self.vk
        mapped = vk.vkMapMemory(self.dev.device, mem, 0, size, 0)
        out = np.frombuffer(bytes(mapped), np.uint8).copy()
        vk.vkUnmapMemory(self.dev.device, mem)
        return out

    def image(self, w: int, h: int, fmt: int, usage: int, levels: int = 1, layers: int = 1,
              cube: bool = False) -> Any:
        vk = self.vk
        d = self.dev.device
        img = self.own(vk.vkDestroyImage, vk.vkCreateImage(d, vk.VkImageCreateInfo(
            flags=vk.VK_IMAGE_CREATE_CUBE_COMPATIBLE_BIT if cube else 0,
            imageType=vk.VK_IMAGE_TYPE_2D, format=fmt, extent=vk.VkExtent3D(w, h, 1),
            mipLevels=levels, arrayLayers=layers, samples=vk.VK_SAMPLE_COUNT_1_BIT,
            tiling=vk.VK_IMAGE_TILING_OPTIMAL, usage=usage,
            sharingMode=vk.VK_SHARING_MODE_EXCLUSIVE,
            initialLayout=vk.VK_IMAGE_LAYOUT_UNDEFINED), None))
        mem = self._memory(vk.vkGetImageMemoryRequirements(d, img), host=False)
        vk.vkBindImageMemory(d, img, mem, 0)
        return img

    def view(self, img: Any, fmt: int, aspect: int, levels: int = 1, first_layer: int = 0,
             layers: int = 1, view_type: int | None = None) -> Any:
        vk = self.vk
        return self.own(vk.vkDestroyImageView, vk.vkCreateImageView(
            self.dev.device, vk.VkImageViewCreateInfo(
                image=img, viewType=vk.VK_IMAGE_VIEW_TYPE_2D if view_type is None else view_type,
                format=fmt, subresourceRange=vk.VkImageSubresourceRange(
                    aspectMask=aspect, baseMipLevel=0, levelCount=levels,
                    baseArrayLayer=first_layer, layerCount=layers)), None))


def _barrier(vk: Any, cmd: Any, img: Any, aspect: int, levels: int, old: int, new: int,
             src_access: int, dst_access: int, src_stage: int, dst_stage: int) -> None:
    b = vk.VkImageMemoryBarrier(
        srcAccessMask=src_access, dstAccessMask=dst_access, oldLayout=old, newLayout=new,
        srcQueueFamilyIndex=vk.VK_QUEUE_FAMILY_IGNORED, dstQueueFamilyIndex=vk.VK_QUEUE_FAMILY_IGNORED,
        image=img, subresourceRange=vk.VkImageSubresourceRange(
            aspectMask=aspect, baseMipLevel=0, levelCount=levels, baseArrayLayer=0, layerCount=1))
    vk.vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, None, 0, None, 1, [b])


def render(scene: Scene) -> np.ndarray:
    """Render target 0 of the scene, float32 (H, W, 4)."""
    return render_result(scene).targets[0]


def render_result(scene: Scene) -> RenderResult:
    """Every render target, the depth buffer and the scene's outputs after all its steps."""
    dev = _device()
    frame = _Frame(dev)
    try:
        return _render(frame, scene)
    finally:
        frame.close()


def _full_barrier(vk: Any, cmd: Any) -> None:
    """Every earlier write visible to every later access: the scene's steps run in order, as
    D3D11's immediate context makes them appear to."""
    mb = vk.VkMemoryBarrier(srcAccessMask=vk.VK_ACCESS_MEMORY_WRITE_BIT,
                            dstAccessMask=vk.VK_ACCESS_MEMORY_READ_BIT | vk.VK_ACCESS_MEMORY_WRITE_BIT)
    vk.vkCmdPipelineBarrier(cmd, vk.VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                            vk.VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, 0, 1, [mb], 0, None, 0, None)


@dataclass
class _Image:
    """A frame target or a scene texture resource, kept in VK_IMAGE_LAYOUT_GENERAL."""

    img: Any
    fmt: Format
    vk_format: int
    aspect: int
    width: int
    height: int
    layers: int
    cube: bool


@dataclass
class _Buffer:
    """A scene structured buffer (host-visible) and its hidden counter."""

    buf: Any
    mem: Any
    size: int
    counter: Any
    counter_mem: Any


class _Resources:
    """The frame's images and buffers by name: "@target0".., "@depth" and the scene's
    resources; views made once."""

    def __init__(self, f: _Frame, cmd: Any, scene: Scene) -> None:
        vk = f.vk
        self.f, self.images, self.buffers = f, {}, {}
        self.views: dict[tuple[Any, ...], Any] = {}
        transfer = vk.VK_IMAGE_USAGE_TRANSFER_SRC_BIT | vk.VK_IMAGE_USAGE_TRANSFER_DST_BIT
        for k, rt in enumerate(scene.render_targets):
            self._image(cmd, f"@target{k}", rt.format, rt.width, rt.height, 1, False,
                        vk.VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | transfer, rt.clear)
        db = scene.depth_buffer
        if db is not None:
            self._image(cmd, "@depth", db.format, scene.width, scene.height, 1, False,
                        vk.VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | transfer,
                        (db.clear, db.clear_stencil))
        usage_bits = {"render_target": vk.VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
                      "depth_stencil": vk.VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                      "shader_resource": vk.VK_IMAGE_USAGE_SAMPLED_BIT,
                      "unordered_access": vk.VK_IMAGE_USAGE_STORAGE_BIT}
        for name, r in scene.resources.items():
            if r.kind == "structured_buffer":
                usage = (vk.VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | vk.VK_BUFFER_USAGE_TRANSFER_SRC_BIT
                         | vk.VK_BUFFER_USAGE_TRANSFER_DST_BIT)
                buf, mem = f.buffer(r.stride * r.count, usage, r.initial_slice())
                cbuf, cmem = f.buffer(16, usage, bytes(16))
                self.buffers[name] = _Buffer(buf, mem, r.stride * r.count, cbuf, cmem)
                continue
            usage = transfer
            for use in r.bind:
                usage |= usage_bits[use]
            self._image(cmd, name, r.format, r.width, r.height, r.array_size, r.cube, usage,
                        r.clear)
        _full_barrier(vk, cmd)

    def _image(self, cmd: Any, name: str, fmt: Format, w: int, h: int, layers: int, cube: bool,
               usage: int, clear: Any) -> None:
        """Create, move to GENERAL and clear (vkCmdClear*Image: the same values D3D11's
        initial data / Clear*View give, UNORM rounding within the comparisons' +-1)."""
        f, vk = self.f, self.f.vk
        vf = _vk_format(fmt)
        depth = fmt in (Format.D32_FLOAT, Format.D16_UNORM, Format.D24_UNORM_S8_UINT)
        aspect = vk.VK_IMAGE_ASPECT_DEPTH_BIT if depth else vk.VK_IMAGE_ASPECT_COLOR_BIT
        if fmt is Format.D24_UNORM_S8_UINT:
            aspect |= vk.VK_IMAGE_ASPECT_STENCIL_BIT
        img = f.image(w, h, vf, usage, 1, layers, cube)
        rng = vk.VkImageSubresourceRange(aspectMask=aspect, baseMipLevel=0, levelCount=1,
                                         baseArrayLayer=0, layerCount=layers)
        b = vk.VkImageMemoryBarrier(
            srcAccessMask=0, dstAccessMask=vk.VK_ACCESS_TRANSFER_WRITE_BIT,
            oldLayout=vk.VK_IMAGE_LAYOUT_UNDEFINED, newLayout=vk.VK_IMAGE_LAYOUT_GENERAL,
            srcQueueFamilyIndex=vk.VK_QUEUE_FAMILY_IGNORED,
            dstQueueFamilyIndex=vk.VK_QUEUE_FAMILY_IGNORED, image=img, subresourceRange=rng)
        vk.vkCmdPipelineBarrier(cmd, vk.VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT,
                                vk.VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, None, 0, None, 1, [b])
        if depth:
            vk.vkCmdClearDepthStencilImage(cmd, img, vk.VK_IMAGE_LAYOUT_GENERAL,
                                           vk.VkClearDepthStencilValue(float(clear[0]), int(clear[1])),
                                           1, [rng])
        else:
            if fmt.dxgi_name.endswith("_UINT"):
                value = vk.VkClearColorValue(uint32=[int(c) for c in clear])
            else:
                value = vk.VkClearColorValue(float32=[float(c) for c in clear])
            vk.vkCmdClearColorImage(cmd, img, vk.VK_IMAGE_LAYOUT_GENERAL, value, 1, [rng])
        self.images[name] = _Image(img, fmt, vf, aspect, w, h, layers, cube)

    def view(self, name: str, first: int = 0, count: int = 1, dimension: str = "TEXTURE2D",
             sampled: bool = False) -> Any:
        """An image view; a sampled depth texture is viewed through its depth aspect."""
        key = (name, first, count, dimension, sampled)
        if key not in self.views:
            vk = self.f.vk
            im = self.images[name]
            aspect = im.aspect
            if sampled and aspect & vk.VK_IMAGE_ASPECT_DEPTH_BIT:
                aspect = vk.VK_IMAGE_ASPECT_DEPTH_BIT
            vt = {"TEXTURE2D": vk.VK_IMAGE_VIEW_TYPE_2D,
                  "TEXTURE2DARRAY": vk.VK_IMAGE_VIEW_TYPE_2D_ARRAY,
                  "TEXTURECUBE": vk.VK_IMAGE_VIEW_TYPE_CUBE}[dimension]
            self.views[key] = self.f.view(im.img, im.vk_format, aspect, 1, first, count, vt)
        return self.views[key]


def _render(f: _Frame, scene: Scene) -> RenderResult:
    vk = f.vk
    d = f.dev.device
    cmd = vk.vkAllocateCommandBuffers(d, vk.VkCommandBufferAllocateInfo(
        commandPool=f.dev.pool, level=vk.VK_COMMAND_BUFFER_LEVEL_PRIMARY, commandBufferCount=1))[0]
    vk.vkBeginCommandBuffer(cmd, vk.VkCommandBufferBeginInfo(
        flags=vk.VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT))
    res = _Resources(f, cmd, scene)

    for number, step in enumerate(scene.draws):
        for u in step.uavs.values():
            if u.initial_count != -1:            # pUAVInitialCounts
                vk.vkCmdFillBuffer(cmd, res.buffers[u.view.resource].counter, 0, 4,
                                   u.initial_count)
        if isinstance(step, DispatchSpec):
            _dispatch(f, cmd, step, res, number)
        else:
            _draw(f, cmd, scene, step, res, number)
        _full_barrier(vk, cmd)

    # read back
    readbacks = []
    color = vk.VK_IMAGE_ASPECT_COLOR_BIT

    def copy(im: _Image, aspect: int, texel_bytes: int) -> list[tuple[Any, int]]:
        out = []
        for layer in range(im.layers):
            size = im.width * im.height * texel_bytes
            buf, mem = f.buffer(size, vk.VK_BUFFER_USAGE_TRANSFER_DST_BIT)
            vk.vkCmdCopyImageToBuffer(cmd, im.img, vk.VK_IMAGE_LAYOUT_GENERAL, buf, 1, [
                vk.VkBufferImageCopy(0, 0, 0, vk.VkImageSubresourceLayers(aspect, 0, layer, 1),
                                     vk.VkOffset3D(0, 0, 0), vk.VkExtent3D(im.width, im.height, 1))])
            out.append((mem, size))
        return out

    def texel_bytes(fmt: Format) -> int:
        from hlslpy.pipeline.formats import format_info
        return format_info(fmt).bytes_per_element

    for k, rt in enumerate(scene.render_targets):
        readbacks.append(copy(res.images[f"@target{k}"], color, texel_bytes(rt.format))[0])
    depth_readback = None
    if scene.depth_buffer is not None:
        im = res.images["@depth"]
        depth_readback = copy(im, vk.VK_IMAGE_ASPECT_DEPTH_BIT,
                              2 if im.fmt is Format.D16_UNORM else 4)[0]
    output_readbacks = {}
    for name in scene.outputs:
        r = scene.resources[name]
        if r.kind == "structured_buffer":
            continue
        im = res.images[name]
        if r.is_depth:
            planes = copy(im, vk.VK_IMAGE_ASPECT_DEPTH_BIT, 2 if im.fmt is Format.D16_UNORM else 4)
            sten = (copy(im, vk.VK_IMAGE_ASPECT_STENCIL_BIT, 1)
                    if im.fmt is Format.D24_UNORM_S8_UINT else None)
            output_readbacks[name] = (planes, sten)
        else:
            output_readbacks[name] = (copy(im, color, texel_bytes(im.fmt)), None)
    vk.vkEndCommandBuffer(cmd)

    fence = f.own(vk.vkDestroyFence, vk.vkCreateFence(d, vk.VkFenceCreateInfo(), None))
    vk.vkQueueSubmit(f.dev.queue, 1, [vk.VkSubmitInfo(pCommandBuffers=[cmd])], fence)
    vk.vkWaitForFences(d, 1, [fence], vk.VK_TRUE, 60 * 10**9)
    vk.vkFreeCommandBuffers(d, f.dev.pool, 1, [cmd])

    H, W = scene.height, scene.width
    images = tuple(_decode_target(rt.format, f.read(mem, size), H, W)
                   for rt, (mem, size) in zip(scene.render_targets, readbacks, strict=True))
    depth_image = None
    if depth_readback is not None:
        mem, size = depth_readback
        depth_image = _decode_depth(scene.depth_buffer.format, f.read(mem, size)).reshape(H, W)
    outputs = {}
    for name in scene.outputs:
        r = scene.resources[name]
        if r.kind == "structured_buffer":
            b = res.buffers[name]
            outputs[name] = f.read(b.mem, b.size).view("<u4").reshape(r.count, r.stride // 4).copy()
            continue
        planes, sten = output_readbacks[name]
        if r.is_depth:
            layers = []
            for k, (mem, size) in enumerate(planes):
                dep = _decode_depth(r.format, f.read(mem, size)).reshape(r.height, r.width)
                st = (f.read(*sten[k]).astype(np.float32).reshape(r.height, r.width)
                      if sten is not None else np.zeros_like(dep))
                layers.append(np.stack([dep, st], axis=-1))
            outputs[name] = np.stack(layers)
        else:
            from hlslpy.pipeline.formats import decode
            outputs[name] = np.stack([decode(r.format, f.read(mem, size).reshape(r.height, r.width, -1))
                                      for mem, size in planes])
    return RenderResult(images, depth_image, outputs)


def _decode_depth(fmt: Format, raw: np.ndarray) -> np.ndarray:
    """Vulkan's buffer layout of a depth aspect -> float32 depth."""
    if fmt is Format.D16_UNORM:
        return (raw.view("<u2").astype(np.float64) / 65535).astype(np.float32)
    if fmt is Format.D24_UNORM_S8_UINT:
        return ((raw.view("<u4") & 0xFFFFFF) / 16777215.0).astype(np.float32)
    return raw.view("<f4").copy()


def _render_pass(f: _Frame, colors: list[_Image], depth: _Image | None) -> Any:
    """One draw's render pass: every attachment loaded and stored in GENERAL layout."""
    vk = f.vk
    general = vk.VK_IMAGE_LAYOUT_GENERAL
    attachments = []
    for im in colors + ([depth] if depth is not None else []):
        attachments.append(vk.VkAttachmentDescription(
            format=im.vk_format, samples=vk.VK_SAMPLE_COUNT_1_BIT,
            loadOp=vk.VK_ATTACHMENT_LOAD_OP_LOAD, storeOp=vk.VK_ATTACHMENT_STORE_OP_STORE,
            stencilLoadOp=vk.VK_ATTACHMENT_LOAD_OP_LOAD,
            stencilStoreOp=vk.VK_ATTACHMENT_STORE_OP_STORE,
            initialLayout=general, finalLayout=general))
    refs = [vk.VkAttachmentReference(i, general) for i in range(len(colors))]
    depth_ref = vk.VkAttachmentReference(len(colors), general) if depth is not None else None
    subpass = vk.VkSubpassDescription(pipelineBindPoint=vk.VK_PIPELINE_BIND_POINT_GRAPHICS,
                                      pColorAttachments=refs or None,
                                      pDepthStencilAttachment=depth_ref)
    return f.own(vk.vkDestroyRenderPass, vk.vkCreateRenderPass(f.dev.device, vk.VkRenderPassCreateInfo(
        pAttachments=attachments, pSubpasses=[subpass]), None))


def _draw(f: _Frame, cmd: Any, scene: Scene, draw: DrawSpec, res: _Resources, number: int) -> None:
    """One draw in its own render pass over the views it binds."""
    vk = f.vk
    if draw.render_target_views is None:
        colors = [res.images[f"@target{k}"] for k in range(len(scene.render_targets))]
        views = [res.view(f"@target{k}") for k in range(len(scene.render_targets))]
        depth = res.images["@depth"] if draw.frame_depth else None
        if depth is not None:
            views.append(res.view("@depth"))
        layers = 1
    else:
        colors = [res.images[v.resource] for v in draw.render_target_views]
        views = [res.view(v.resource, v.first_slice, v.array_size,
                          "TEXTURE2D" if v.dimension == "TEXTURE2D" else "TEXTURE2DARRAY")
                 for v in draw.render_target_views]
        dv = draw.depth_view
        depth = res.images[dv.resource] if dv is not None else None
        if dv is not None:
            views.append(res.view(dv.resource, dv.first_slice, dv.array_size,
                                  "TEXTURE2D" if dv.dimension == "TEXTURE2D" else "TEXTURE2DARRAY"))
        first = (draw.render_target_views + ((dv,) if dv is not None else ()))[0]
        layers = first.array_size
    size_of = (colors + [depth])[0]
    w, h = size_of.width, size_of.height
    render_pass = _render_pass(f, colors, depth)
    framebuffer = f.own(vk.vkDestroyFramebuffer, vk.vkCreateFramebuffer(
        f.dev.device, vk.VkFramebufferCreateInfo(renderPass=render_pass, pAttachments=views,
                                                 width=w, height=h, layers=layers), None))
    p = _prepare_draw(f, cmd, draw, render_pass, len(colors), number, (w, h), res)
    vk.vkCmdBeginRenderPass(cmd, vk.VkRenderPassBeginInfo(
        renderPass=render_pass, framebuffer=framebuffer,
        renderArea=vk.VkRect2D(vk.VkOffset2D(0, 0), vk.VkExtent2D(w, h))),
        vk.VK_SUBPASS_CONTENTS_INLINE)
    _record_draw(vk, cmd, draw, p)
    vk.vkCmdEndRenderPass(cmd)


def _dispatch(f: _Frame, cmd: Any, step: DispatchSpec, res: _Resources, number: int) -> None:
    vk = f.vk
    d = f.dev.device
    mod = _reflect(compile_hlsl(step.cs, step.defines))
    code = mod.code()
    sm = f.own(vk.vkDestroyShaderModule, vk.vkCreateShaderModule(
        d, vk.VkShaderModuleCreateInfo(codeSize=len(code), pCode=code), None))
    resources = {b: (t, vk.VK_SHADER_STAGE_COMPUTE_BIT) for b, t in mod.resources.items()}
    set_layout, layout, dset = _descriptor_set(f, cmd, step, resources, res)
    # the stage struct is kept alive in a variable: the create info copies it by value, so a
    # temporary's pName buffer would be freed before the call
    stage = vk.VkPipelineShaderStageCreateInfo(stage=vk.VK_SHADER_STAGE_COMPUTE_BIT, module=sm,
                                               pName=mod.entry)
    info = vk.VkComputePipelineCreateInfo(stage=stage, layout=layout)
    pipeline = f.own(vk.vkDestroyPipeline,
                     vk.vkCreateComputePipelines(d, None, 1, [info], None)[0])
    vk.vkCmdBindPipeline(cmd, vk.VK_PIPELINE_BIND_POINT_COMPUTE, pipeline)
    if dset is not None:
        vk.vkCmdBindDescriptorSets(cmd, vk.VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, [dset],
                                   0, None)
    vk.vkCmdDispatch(cmd, *step.groups)


@dataclass
class _Prepared:
    pipeline: Any
    layout: Any
    descriptor_set: Any
    vertex_buffer: Any
    index_buffer: Any


def _prepare_draw(f: _Frame, cmd: Any, draw: DrawSpec, render_pass: Any, n_targets: int,
                  number: int, size: tuple[int, int], res: _Resources) -> _Prepared:
    vk = f.vk
    d = f.dev.device
    what = f"draw {number}"

    # shaders, linked by semantic
    modules = {s.stage: _reflect(compile_hlsl(s, draw.defines)) for s in draw.shaders}
    vs, gs, ps = modules["vs"], modules.get("gs"), modules.get("ps")
    last = vs
    if gs is not None:
        _link(vs, gs, f"{what} geometry shader")
        last = gs
    if ps is not None:
        _link(last, ps, f"{what} pixel shader")
    stage_bits = {"vs": vk.VK_SHADER_STAGE_VERTEX_BIT, "gs": vk.VK_SHADER_STAGE_GEOMETRY_BIT,
                  "ps": vk.VK_SHADER_STAGE_FRAGMENT_BIT}
    stages = []
    for stage, mod in modules.items():
        code = mod.code()
        sm = f.own(vk.vkDestroyShaderModule, vk.vkCreateShaderModule(
            d, vk.VkShaderModuleCreateInfo(codeSize=len(code), pCode=code), None))
        stages.append(vk.VkPipelineShaderStageCreateInfo(stage=stage_bits[stage], module=sm,
                                                         pName=mod.entry))

    # vertex input: layout elements to VS inputs by semantic
    elements = {(e.semantic.upper(), e.index): e for e in draw.input_layout}
    attributes = []
    for key, word in vs.inputs.items():
        e = elements.get(key)
        if e is None:
            raise LavapipeError(f"{what}: the vertex shader reads {key[0]}{key[1]}, which the "
                                "input layout does not provide")
        attributes.append(vk.VkVertexInputAttributeDescription(
            location=vs.location(word), binding=0, format=_vk_format(e.format), offset=e.offset))
    vb = draw.vertex_buffer
    stride = vb.stride if vb is not None else 0
    bindings = [vk.VkVertexInputBindingDescription(0, stride, vk.VK_VERTEX_INPUT_RATE_VERTEX)]
    vertex_input = vk.VkPipelineVertexInputStateCreateInfo(
        pVertexBindingDescriptions=bindings if attributes else None,
        pVertexAttributeDescriptions=attributes or None)
    vertex_buffer = None
    if attributes:
        data = vb.data if vb is not None else bytes(64)
        vertex_buffer, _ = f.buffer(len(data), vk.VK_BUFFER_USAGE_VERTEX_BUFFER_BIT, data)
    index_buffer = None
    if draw.index_buffer is not None:
        index_buffer, _ = f.buffer(len(draw.index_buffer.data), vk.VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                                   draw.index_buffer.data)

    assembly = vk.VkPipelineInputAssemblyStateCreateInfo(
        topology=_topology(draw.topology),
        primitiveRestartEnable=vk.VK_TRUE if draw.indexed and draw.topology.is_strip else vk.VK_FALSE)

    # viewport (negative height keeps D3D's y-down window) and scissor
    vp = draw.viewport
    viewport = vk.VkViewport(x=vp.top_left_x, y=vp.top_left_y + vp.height, width=vp.width,
                             height=-vp.height, minDepth=vp.min_depth, maxDepth=vp.max_depth)
    x0, y0, x1, y1 = vp.scissor_rect()
    if draw.rasterizer.scissor_enable and draw.scissor is not None:
        sx0, sy0, sx1, sy1 = draw.scissor
        x0, y0, x1, y1 = max(x0, sx0), max(y0, sy0), min(x1, sx1), min(y1, sy1)
    x0, y0 = max(0, x0), max(0, y0)
    x1, y1 = min(size[0], x1), min(size[1], y1)
    scissor = vk.VkRect2D(vk.VkOffset2D(x0, y0), vk.VkExtent2D(max(0, x1 - x0), max(0, y1 - y0)))
    viewport_state = vk.VkPipelineViewportStateCreateInfo(pViewports=[viewport],
                                                          pScissors=[scissor])

    rs = draw.rasterizer
    line_state = vk.VkPipelineRasterizationLineStateCreateInfoEXT(
        lineRasterizationMode=vk.VK_LINE_RASTERIZATION_MODE_BRESENHAM_EXT)
    bias = bool(rs.depth_bias or rs.slope_scaled_depth_bias)
    raster = vk.VkPipelineRasterizationStateCreateInfo(
        pNext=line_state, depthClampEnable=vk.VK_FALSE if rs.depth_clip_enable else vk.VK_TRUE,
        polygonMode=vk.VK_POLYGON_MODE_FILL if rs.fill_mode is FillMode.SOLID
        else vk.VK_POLYGON_MODE_LINE,
        cullMode={CullMode.NONE: vk.VK_CULL_MODE_NONE, CullMode.FRONT: vk.VK_CULL_MODE_FRONT_BIT,
                  CullMode.BACK: vk.VK_CULL_MODE_BACK_BIT}[rs.cull_mode],
        frontFace=vk.VK_FRONT_FACE_COUNTER_CLOCKWISE if rs.front_counter_clockwise
        else vk.VK_FRONT_FACE_CLOCKWISE,
        depthBiasEnable=vk.VK_TRUE if bias else vk.VK_FALSE,
        depthBiasConstantFactor=float(rs.depth_bias), depthBiasClamp=rs.depth_bias_clamp,
        depthBiasSlopeFactor=rs.slope_scaled_depth_bias, lineWidth=1.0)
    multisample = vk.VkPipelineMultisampleStateCreateInfo(
        rasterizationSamples=vk.VK_SAMPLE_COUNT_1_BIT)
    ds = draw.depth_stencil
    depth_state = vk.VkPipelineDepthStencilStateCreateInfo(
        depthTestEnable=vk.VK_TRUE if ds.depth_enable else vk.VK_FALSE,
        depthWriteEnable=vk.VK_TRUE if ds.depth_enable
        and ds.depth_write_mask is DepthWriteMask.ALL else vk.VK_FALSE,
        depthCompareOp=int(ds.depth_func) - 1, minDepthBounds=0.0, maxDepthBounds=1.0,
        stencilTestEnable=vk.VK_TRUE if ds.stencil_enable else vk.VK_FALSE,
        front=_stencil_face(ds.front_face, ds, draw.stencil_ref),
        back=_stencil_face(ds.back_face, ds, draw.stencil_ref))
    written = set()
    if ps is not None:
        written = {idx for (name, idx) in ps.outputs if name == "SV_TARGET"}
    attachments = []
    for i in range(n_targets):
        tb = draw.blend.render_target[i if draw.blend.independent_blend_enable else 0]
        mask = int(tb.render_target_write_mask) if i in written else 0
        attachments.append(vk.VkPipelineColorBlendAttachmentState(
            blendEnable=vk.VK_TRUE if tb.blend_enable else vk.VK_FALSE,
            srcColorBlendFactor=_blend_factor(tb.src_blend),
            dstColorBlendFactor=_blend_factor(tb.dest_blend), colorBlendOp=_blend_op(tb.blend_op),
            srcAlphaBlendFactor=_blend_factor(tb.src_blend_alpha),
            dstAlphaBlendFactor=_blend_factor(tb.dest_blend_alpha),
            alphaBlendOp=_blend_op(tb.blend_op_alpha), colorWriteMask=mask))
    blend = vk.VkPipelineColorBlendStateCreateInfo(pAttachments=attachments,
                                                   blendConstants=list(draw.blend_factor))

    # descriptors: the union of what the stages declare, bound from the scene's registers
    resources: dict[int, tuple[int, int]] = {}
    for stage, mod in modules.items():
        for b, dtype in mod.resources.items():
            prev = resources.get(b, (dtype, 0))
            resources[b] = (dtype, prev[1] | stage_bits[stage])
    _set_layout, pipeline_layout, descriptor_set = _descriptor_set(f, cmd, draw, resources, res)

    info = vk.VkGraphicsPipelineCreateInfo(
        pStages=stages, pVertexInputState=vertex_input, pInputAssemblyState=assembly,
        pViewportState=viewport_state, pRasterizationState=raster,
        pMultisampleState=multisample, pDepthStencilState=depth_state,
        pColorBlendState=blend, layout=pipeline_layout, renderPass=render_pass, subpass=0)
    pipeline = f.own(vk.vkDestroyPipeline,
                     vk.vkCreateGraphicsPipelines(d, None, 1, [info], None)[0])
    return _Prepared(pipeline, pipeline_layout, descriptor_set, vertex_buffer, index_buffer)


def _stencil_face(face: Any, ds: Any, ref: int) -> Any:
    """D3D11_DEPTH_STENCILOP_DESC -> VkStencilOpState (D3D11_STENCIL_OP_x = VK_STENCIL_OP_x + 1
    in the same order; masks and StencilRef are shared by both faces in D3D11)."""
    vk = _vk()
    return vk.VkStencilOpState(
        failOp=int(face.stencil_fail_op) - 1, passOp=int(face.stencil_pass_op) - 1,
        depthFailOp=int(face.stencil_depth_fail_op) - 1,
        compareOp=int(face.stencil_func) - 1, compareMask=ds.stencil_read_mask,
        writeMask=ds.stencil_write_mask, reference=ref)


def _descriptor_set(f: _Frame, cmd: Any, step: Any, resources: dict[int, tuple[int, int]],
                    res: _Resources) -> tuple[Any, Any, Any]:
    """The set layout, pipeline layout and descriptor set of a draw or dispatch: the union of
    what its stages declare, bound from the step's registers."""
    vk = f.vk
    d = f.dev.device
    layout_bindings = [vk.VkDescriptorSetLayoutBinding(binding=b, descriptorType=t,
                                                       descriptorCount=1, stageFlags=s)
                       for b, (t, s) in sorted(resources.items())]
    set_layout = f.own(vk.vkDestroyDescriptorSetLayout, vk.vkCreateDescriptorSetLayout(
        d, vk.VkDescriptorSetLayoutCreateInfo(pBindings=layout_bindings or None), None))
    pipeline_layout = f.own(vk.vkDestroyPipelineLayout, vk.vkCreatePipelineLayout(
        d, vk.VkPipelineLayoutCreateInfo(pSetLayouts=[set_layout]), None))
    if not resources:
        return set_layout, pipeline_layout, None
    counts: dict[int, int] = {}
    for t, _ in resources.values():
        counts[t] = counts.get(t, 0) + 1
    pool = f.own(vk.vkDestroyDescriptorPool, vk.vkCreateDescriptorPool(d, vk.VkDescriptorPoolCreateInfo(
        maxSets=1, pPoolSizes=[vk.VkDescriptorPoolSize(t, n) for t, n in counts.items()]), None))
    dset = vk.vkAllocateDescriptorSets(d, vk.VkDescriptorSetAllocateInfo(
        descriptorPool=pool, pSetLayouts=[set_layout]))[0]
    general = vk.VK_IMAGE_LAYOUT_GENERAL
    writes = []

    def write(b: int, t: int, **info: Any) -> None:
        writes.append(vk.VkWriteDescriptorSet(dstSet=dset, dstBinding=b, descriptorCount=1,
                                              descriptorType=t, **info))

    for b, (t, _) in sorted(resources.items()):
        if t == vk.VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER:
            cb = step.cbuffers.get(b)
            data = cb.data if cb is not None else bytes(65536)
            buf, _ = f.buffer(len(data), vk.VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, data)
            write(b, t, pBufferInfo=[vk.VkDescriptorBufferInfo(buffer=buf, offset=0, range=len(data))])
        elif t == vk.VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE:
            slot = b - _TEXTURE_SHIFT
            v = step.resource_views.get(slot)
            if v is not None:
                view = res.view(v.resource, v.first_slice, v.array_size, v.dimension, sampled=True)
                layout = general
            else:
                view = _texture_view(f, cmd, step.textures.get(slot))
                layout = vk.VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL
            write(b, t, pImageInfo=[vk.VkDescriptorImageInfo(imageView=view, imageLayout=layout)])
        elif t == vk.VK_DESCRIPTOR_TYPE_SAMPLER:
            spec = step.samplers.get(b - _SAMPLER_SHIFT)
            write(b, t, pImageInfo=[vk.VkDescriptorImageInfo(sampler=_sampler(f, spec))])
        else:
            counter = b >= _COUNTER_SHIFT
            slot = b - (_COUNTER_SHIFT if counter else _UAV_SHIFT)
            u = step.uavs.get(slot)
            if u is None:
                raise LavapipeError(f"the shader uses u{slot}, which the scene does not bind")
            if t == vk.VK_DESCRIPTOR_TYPE_STORAGE_IMAGE:
                v = u.view
                view = res.view(v.resource, v.first_slice, v.array_size, v.dimension)
                write(b, t, pImageInfo=[vk.VkDescriptorImageInfo(imageView=view, imageLayout=general)])
            else:
                sb = res.buffers[u.view.resource]
                buf, size = (sb.counter, 4) if counter else (sb.buf, sb.size)
                write(b, t, pBufferInfo=[vk.VkDescriptorBufferInfo(buffer=buf, offset=0, range=size)])
    vk.vkUpdateDescriptorSets(d, len(writes), writes, 0, None)
    return set_layout, pipeline_layout, dset


def _texture_view(f: _Frame, cmd: Any, tex: Any) -> Any:
    """Upload a scene texture (every mip level); an unbound slot gets a 1x1 (0, 0, 0, 0)."""
    vk = f.vk
    if tex is None:
        fmt, levels = vk.VK_FORMAT_R8G8B8A8_UNORM, [(1, 1, bytes(4))]
    else:
        fmt = _vk_format(tex.format)
        levels = [(lv.width, lv.height, lv.data) for lv in tex.levels]
    data = b"".join(lv[2] for lv in levels)
    staging, _ = f.buffer(len(data), vk.VK_BUFFER_USAGE_TRANSFER_SRC_BIT, data)
    img = f.image(levels[0][0], levels[0][1], fmt, vk.VK_IMAGE_USAGE_SAMPLED_BIT
                  | vk.VK_IMAGE_USAGE_TRANSFER_DST_BIT, len(levels))
    aspect = vk.VK_IMAGE_ASPECT_COLOR_BIT
    _barrier(vk, cmd, img, aspect, len(levels), vk.VK_IMAGE_LAYOUT_UNDEFINED,
             vk.VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 0, vk.VK_ACCESS_TRANSFER_WRITE_BIT,
             vk.VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, vk.VK_PIPELINE_STAGE_TRANSFER_BIT)
    regions = []
    offset = 0
    for level, (w, h, raw) in enumerate(levels):
        regions.append(vk.VkBufferImageCopy(offset, 0, 0, vk.VkImageSubresourceLayers(
            aspect, level, 0, 1), vk.VkOffset3D(0, 0, 0), vk.VkExtent3D(w, h, 1)))
        offset += len(raw)
    vk.vkCmdCopyBufferToImage(cmd, staging, img, vk.VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                              len(regions), regions)
    _barrier(vk, cmd, img, aspect, len(levels), vk.VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
             vk.VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL, vk.VK_ACCESS_TRANSFER_WRITE_BIT,
             vk.VK_ACCESS_SHADER_READ_BIT, vk.VK_PIPELINE_STAGE_TRANSFER_BIT,
             vk.VK_PIPELINE_STAGE_VERTEX_SHADER_BIT | vk.VK_PIPELINE_STAGE_FRAGMENT_SHADER_BIT
             | vk.VK_PIPELINE_STAGE_GEOMETRY_SHADER_BIT)
    return f.view(img, fmt, aspect, len(levels))


def _sampler(f: _Frame, spec: Any) -> Any:
    """A VkSampler for a scene sampler (D3D11's default sampler when the slot is empty)."""
    vk = f.vk
    desc = spec.desc if spec is not None else SamplerDesc()
    info = desc.filter.decode()
    lin = vk.VK_FILTER_LINEAR
    pt = vk.VK_FILTER_NEAREST
    border = vk.VkSamplerCustomBorderColorCreateInfoEXT(
        customBorderColor=vk.VkClearColorValue(float32=list(desc.border_color)),
        format=vk.VK_FORMAT_UNDEFINED)
    sampler = vk.vkCreateSampler(f.dev.device, vk.VkSamplerCreateInfo(
        pNext=border,
        magFilter=lin if info.mag is FilterType.LINEAR else pt,
        minFilter=lin if info.min is FilterType.LINEAR else pt,
        mipmapMode=vk.VK_SAMPLER_MIPMAP_MODE_LINEAR if info.mip is FilterType.LINEAR
        else vk.VK_SAMPLER_MIPMAP_MODE_NEAREST,
        addressModeU=_address(desc.address_u), addressModeV=_address(desc.address_v),
        addressModeW=_address(desc.address_w), mipLodBias=desc.mip_lod_bias,
        anisotropyEnable=vk.VK_TRUE if info.anisotropic else vk.VK_FALSE,
        maxAnisotropy=float(max(1, desc.max_anisotropy)),
        compareEnable=vk.VK_TRUE if desc.filter.is_comparison else vk.VK_FALSE,
        compareOp=int(desc.comparison_func) - 1,
        minLod=max(0.0, min(desc.min_lod, 1000.0)),
        maxLod=max(0.0, min(desc.max_lod, vk.VK_LOD_CLAMP_NONE)),
        borderColor=vk.VK_BORDER_COLOR_FLOAT_CUSTOM_EXT), None)
    return f.own(vk.vkDestroySampler, sampler)


def _record_draw(vk: Any, cmd: Any, draw: DrawSpec, p: _Prepared) -> None:
    vk.vkCmdBindPipeline(cmd, vk.VK_PIPELINE_BIND_POINT_GRAPHICS, p.pipeline)
    if p.descriptor_set is not None:
        vk.vkCmdBindDescriptorSets(cmd, vk.VK_PIPELINE_BIND_POINT_GRAPHICS, p.layout, 0, 1,
                                   [p.descriptor_set], 0, None)
    if p.vertex_buffer is not None:
        vk.vkCmdBindVertexBuffers(cmd, 0, 1, [p.vertex_buffer], [0])
    if draw.index_buffer is not None:
        vk.vkCmdBindIndexBuffer(cmd, p.index_buffer, 0,
                                vk.VK_INDEX_TYPE_UINT16 if draw.index_buffer.format is Format.R16_UINT
                                else vk.VK_INDEX_TYPE_UINT32)
        vk.vkCmdDrawIndexed(cmd, draw.index_count, draw.instance_count, draw.start_index,
                            draw.base_vertex, draw.start_instance)
    else:
        vk.vkCmdDraw(cmd, draw.vertex_count, draw.instance_count, draw.start_vertex,
                     draw.start_instance)
