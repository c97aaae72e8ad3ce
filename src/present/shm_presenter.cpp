// The shared-memory presenter: per frame in flight host memory that an XImage describes and the
// X server maps (XShmPutImage) or reads from the socket (XPutImage), imported into Vulkan. Where
// the device can render into a linear image over imported memory (lavapipe can), the renderer
// draws straight into it; elsewhere it draws into an image of its own that is copied into a
// buffer over that memory.
#include "present/shm_presenter.h"

#include <sys/ipc.h>
#include <sys/shm.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include "base/error.h"
#include "base/memory.h"

// Xlib last: its macros (None, Bool, Status, True, False) would clash with the headers above.
#include <X11/Xlib.h>
#include <X11/Xutil.h>
#include <X11/extensions/XShm.h>

namespace halfway::present {
namespace {

// Errors the server reports while an attach is tried (XShmAttach of a segment the server
// cannot reach: a remote display, another IPC namespace). Xlib's error handler is global to
// the process; it is swapped in only around that request, on the thread that runs every X
// call of this program.
int attachErrors = 0;
int countAttachError(Display*, XErrorEvent*) {
    ++attachErrors;
    return 0;
}

// XShmAttach, then a round trip so that an error for it has arrived; false on an error.
bool attachAndSync(Display* display, XShmSegmentInfo* info) {
    XSync(display, False); // errors of earlier requests go to the handler they were made under
    attachErrors = 0;
    auto previous = XSetErrorHandler(countAttachError);
    XShmAttach(display, info);
    XSync(display, False);
    XSetErrorHandler(previous);
    return attachErrors == 0;
}

std::size_t roundUp(std::size_t bytes, std::size_t alignment) {
    return (bytes + alignment - 1) / alignment * alignment;
}

// Whether the device renders into, copies into and reads a linear image of `format` bound to
// imported host memory: then a frame needs no copy into that memory.
bool rendersIntoHostMemory(const vk::Context& context, ::vk::Format format) {
    using Feature = ::vk::FormatFeatureFlagBits;
    const ::vk::FormatFeatureFlags needed =
        Feature::eColorAttachment | Feature::eTransferSrc | Feature::eTransferDst;
    if ((context.physicalDevice.getFormatProperties(format).linearTilingFeatures & needed) !=
        needed)
        return false;
    const ::vk::PhysicalDeviceExternalImageFormatInfo external{
        .handleType = ::vk::ExternalMemoryHandleTypeFlagBits::eHostAllocationEXT};
    using Usage = ::vk::ImageUsageFlagBits;
    try {
        const auto properties =
            context.physicalDevice.getImageFormatProperties2<::vk::ImageFormatProperties2,
                                                             ::vk::ExternalImageFormatProperties>(
                {.pNext = &external,
                 .format = format,
                 .type = ::vk::ImageType::e2D,
                 .tiling = ::vk::ImageTiling::eLinear,
                 .usage = Usage::eColorAttachment | Usage::eTransferSrc | Usage::eTransferDst,
                 .flags = ::vk::ImageCreateFlagBits::eMutableFormat});
        const auto features = properties.get<::vk::ExternalImageFormatProperties>()
                                  .externalMemoryProperties.externalMemoryFeatures;
        using External = ::vk::ExternalMemoryFeatureFlagBits;
        return (features & External::eImportable) && !(features & External::eDedicatedOnly);
    } catch (const ::vk::FormatNotSupportedError&) {
        return false;
    }
}

} // namespace

struct ShmPresenter::X11 {
    Display* display = nullptr;
    Window window = 0;
    Visual* visual = nullptr;
    int depth = 0;
    GC gc = nullptr;
    GC unchanged = nullptr;  // GXnoop: a put through it reads the memory and changes no pixel
    bool shm = false;        // the server maps the images' memory
    int completionType = -1; // ShmCompletion's event type on this connection
    std::string why;         // why it does not, when it does not

    X11() = default;
    X11(const X11&) = delete;
    X11& operator=(const X11&) = delete;
    ~X11() {
        if (gc) XFreeGC(display, gc);
        if (unchanged) XFreeGC(display, unchanged);
        if (display) XCloseDisplay(display);
    }
};

struct ShmPresenter::HostMemory {
    X11& x11;
    std::size_t size = 0;
    void* data = nullptr;
    XShmSegmentInfo info{.shmseg = 0, .shmid = -1, .shmaddr = nullptr, .readOnly = True};
    bool attached = false; // by the server

    HostMemory(X11& x, std::size_t bytes, std::size_t alignment) : x11(x), size(bytes) {
        if (!x11.shm) {
            data = std::aligned_alloc(alignment, size);
            if (!data) throwIo("window: cannot allocate " + std::to_string(size) + " bytes");
            populatePages(data, size);
            return;
        }
        info.shmid = shmget(IPC_PRIVATE, size, IPC_CREAT | 0600);
        if (info.shmid < 0)
            throwIo("window: shmget of " + std::to_string(size) +
                    " bytes failed: " + std::strerror(errno));
        void* address = shmat(info.shmid, nullptr, 0);
        if (address == reinterpret_cast<void*>(-1)) {
            const int error = errno;
            shmctl(info.shmid, IPC_RMID, nullptr);
            throwIo(std::string("window: shmat failed: ") + std::strerror(error));
        }
        data = info.shmaddr = static_cast<char*>(address);
        populatePages(data, size);
        attached = attachAndSync(x11.display, &info);
        // Marked for removal at once: the system frees it when both sides have detached, even
        // if this process dies.
        shmctl(info.shmid, IPC_RMID, nullptr);
        if (!attached) {
            shmdt(address);
            throwIo("window: the X server could not attach a shared-memory segment");
        }
        if (reinterpret_cast<std::uintptr_t>(data) % alignment != 0) {
            XShmDetach(x11.display, &info);
            shmdt(address);
            throwDevice("window: shared memory is not aligned to the device's " +
                        std::to_string(alignment) + " bytes for imported host memory");
        }
    }
    HostMemory(const HostMemory&) = delete;
    HostMemory& operator=(const HostMemory&) = delete;
    // The caller makes the round trip that completes the server's detach (one for all slots).
    ~HostMemory() {
        if (info.shmid < 0) {
            std::free(data);
            return;
        }
        if (attached) XShmDetach(x11.display, &info);
        shmdt(info.shmaddr);
    }
};

struct ShmPresenter::Slot {
    // Members in creation order: the image and buffer go before the memory they are bound to,
    // the imported memory before the host memory under it.
    vk::Image image; // the renderer's target when it is copied out
    std::unique_ptr<HostMemory> host;
    ::vk::raii::DeviceMemory imported{nullptr};
    ::vk::raii::Buffer buffer{nullptr};        // over `imported`, the image's copy lands here
    vk::Image shared;                          // over `imported`, the renderer's target when direct
    ::vk::raii::ImageView sharedSrgb{nullptr}; // `shared` seen as sRGB: the encoding is a view
    XImage* ximage = nullptr;                  // over host->data, not owning it
    bool awaiting = false;                     // put with MIT-SHM, its ShmCompletion not yet seen

    Slot() = default;
    Slot(const Slot&) = delete;
    Slot& operator=(const Slot&) = delete;
    ~Slot() {
        if (!ximage) return;
        ximage->data = nullptr; // host memory is not Xlib's to free
        XDestroyImage(ximage);
    }
};

ShmPresenter::ShmPresenter(const vk::Context& context, const X11Target& target, int framesInFlight,
                           bool vsync, TestFaults faults, Log log)
    : context_(context), vsync_(vsync), faults_(std::move(faults)), log_(std::move(log)),
      x11_(std::make_unique<X11>()) {
    const std::string device = context.properties.deviceName.data();
    if (!context.hostMemoryImport)
        throwDevice(device + " cannot import host memory (VK_EXT_external_memory_host)");
    hostAlignment_ = std::max<::vk::DeviceSize>(
        context.physicalDevice
            .getProperties2<::vk::PhysicalDeviceProperties2,
                            ::vk::PhysicalDeviceExternalMemoryHostPropertiesEXT>()
            .get<::vk::PhysicalDeviceExternalMemoryHostPropertiesEXT>()
            .minImportedHostPointerAlignment,
        ::vk::DeviceSize(sysconf(_SC_PAGESIZE)));

    // Its own connection: GLFW's event loop would take the completion events from its own.
    X11& x = *x11_;
    x.display = XOpenDisplay(target.display.c_str());
    if (!x.display) throwIo("window: cannot open the display \"" + target.display + "\" again");
    x.window = Window(target.window);
    XWindowAttributes attributes{};
    if (!XGetWindowAttributes(x.display, x.window, &attributes))
        throwIo("window: the X server does not know the window");
    x.visual = attributes.visual;
    x.depth = attributes.depth;
    // B, G, R, X bytes in memory are the pixels of a 24-bit TrueColor visual with 32-bit
    // little-endian pixels: the B8G8R8A8 image's bytes go to the server as they are.
    XImage* probe =
        XCreateImage(x.display, x.visual, unsigned(x.depth), ZPixmap, 0, nullptr, 1, 1, 32, 0);
    const bool bgrx = probe && x.visual->c_class == TrueColor && x.depth == 24 &&
                      x.visual->red_mask == 0xff0000 && x.visual->green_mask == 0xff00 &&
                      x.visual->blue_mask == 0xff && probe->bits_per_pixel == 32 &&
                      probe->byte_order == LSBFirst;
    if (probe) XDestroyImage(probe);
    if (!bgrx)
        throwDevice("window: the X window's visual is not 24-bit TrueColor with 32-bit BGRX "
                    "pixels (depth " +
                    std::to_string(x.depth) + ")");
    x.gc = XCreateGC(x.display, x.window, 0, nullptr);
    XGCValues noop{};
    noop.function = GXnoop;
    x.unchanged = XCreateGC(x.display, x.window, GCFunction, &noop);

    // Whether the server can map this process's memory: a probe segment, attached and
    // detached.
    if (!XShmQueryExtension(x.display)) {
        x.why = "the server has no MIT-SHM extension";
    } else {
        x.shm = true;
        try {
            HostMemory probeSegment(x, std::size_t(hostAlignment_), std::size_t(hostAlignment_));
        } catch (const Error& e) {
            x.shm = false;
            x.why = e.what();
            if (x.why.rfind("window: ", 0) == 0) x.why.erase(0, 8); // inside the log's line
        }
        XSync(x.display, False);
        x.completionType = XShmGetEventBase(x.display) + ShmCompletion;
    }
    direct_ = rendersIntoHostMemory(context, ::vk::Format::eB8G8R8A8Unorm) &&
              rendersIntoHostMemory(context, ::vk::Format::eB8G8R8A8Srgb);
    if (log_)
        log_(std::string("shm presenter: ") +
             (direct_ ? "frames drawn straight into the imported memory (linear images)"
                      : "frames copied into the imported memory"));
    if (log_)
        log_("shm presenter on " + target.display + ": " +
             (x.shm ? "XShmPutImage (the server maps the images)" : "XPutImage (" + x.why + ")"));

    auto cmds = context.device.allocateCommandBuffers(
        {.commandPool = *context.commandPool,
         .level = ::vk::CommandBufferLevel::ePrimary,
         .commandBufferCount = std::uint32_t(framesInFlight)});
    for (auto& cmd : cmds) {
        cmds_.push_back(std::move(cmd));
        fences_.push_back(
            context.device.createFence({.flags = ::vk::FenceCreateFlagBits::eSignaled}));
    }
}

ShmPresenter::~ShmPresenter() {
    waitIdleQuietly(context_.device); // the frames in flight still use the slots
    destroySlots();
    if (log_ && !clock_.summary().empty()) log_("shm presenter: " + clock_.summary());
}

int ShmPresenter::segmentsHeld() {
    std::ifstream table("/proc/sysvipc/shm");
    if (!table) return -1;
    std::string line;
    std::getline(table, line); // the header: key shmid perms size cpid lpid nattch ...
    const long self = long(getpid());
    int held = 0;
    while (std::getline(table, line)) {
        std::istringstream fields(line);
        long key = 0, id = 0, perms = 0, size = 0, creator = 0;
        if (fields >> key >> id >> perms >> size >> creator && creator == self) ++held;
    }
    return held;
}

void ShmPresenter::waitForCompletion(Slot& slot) {
    while (slot.awaiting) {
        XEvent event;
        XNextEvent(x11_->display, &event); // flushes what is queued first
        if (event.type != x11_->completionType) continue;
        const auto& done = reinterpret_cast<const XShmCompletionEvent&>(event);
        for (auto& s : slots_)
            if (s->host->info.shmseg == done.shmseg) s->awaiting = false;
    }
}

void ShmPresenter::destroySlots() {
    for (auto& slot : slots_)
        waitForCompletion(*slot); // the server may still read them
    const bool detach = !slots_.empty() && x11_->shm;
    slots_.clear();
    if (detach) XSync(x11_->display, False); // the server has detached every segment
}

bool ShmPresenter::prepare(::vk::Extent2D framebuffer, bool srgb, bool force) {
    if (!stale_ && !force && srgb == srgb_ && framebuffer == extent_) return false;
    if (direct_ && !stale_ && framebuffer == extent_ && !slots_.empty()) {
        // The same memory serves either encoding through the other view: no wait, no new
        // segments, and the frames in flight keep the view they were recorded with.
        srgb_ = srgb;
        format_ = srgb ? ::vk::Format::eB8G8R8A8Srgb : ::vk::Format::eB8G8R8A8Unorm;
        if (log_) log_("shm presenter: frames now " + ::vk::to_string(format_));
        return true;
    }
    context_.device.waitIdle(); // the frames in flight still use the old images
    destroySlots();
    // The formats the swapchain takes on lavapipe: the renderer's passes write either.
    format_ = srgb ? ::vk::Format::eB8G8R8A8Srgb : ::vk::Format::eB8G8R8A8Unorm;
    extent_ = framebuffer;
    X11& x = *x11_;
    constexpr auto kHost = ::vk::ExternalMemoryHandleTypeFlagBits::eHostAllocationEXT;
    using Usage = ::vk::ImageUsageFlagBits;
    // Transfer dst: compute's codes are copied in; transfer src: the panel reads the frame, and a
    // copied-out target is copied to the memory.
    const ::vk::ImageUsageFlags usage =
        Usage::eColorAttachment | Usage::eTransferDst | Usage::eTransferSrc;
    const std::array<::vk::Format, 2> encodings{::vk::Format::eB8G8R8A8Unorm,
                                                ::vk::Format::eB8G8R8A8Srgb};
    const ::vk::ImageFormatListCreateInfo formatList{.viewFormatCount = 2,
                                                     .pViewFormats = encodings.data()};
    const ::vk::ExternalMemoryImageCreateInfo externalImage{.pNext = &formatList,
                                                            .handleTypes = kHost};
    const ::vk::ImageCreateInfo linearInfo{.pNext = &externalImage,
                                           .flags = ::vk::ImageCreateFlagBits::eMutableFormat,
                                           .imageType = ::vk::ImageType::e2D,
                                           .format = encodings[0],
                                           .extent = {extent_.width, extent_.height, 1},
                                           .mipLevels = 1,
                                           .arrayLayers = 1,
                                           .samples = ::vk::SampleCountFlagBits::e1,
                                           .tiling = ::vk::ImageTiling::eLinear,
                                           .usage = usage,
                                           .sharingMode = ::vk::SharingMode::eExclusive,
                                           .initialLayout = ::vk::ImageLayout::eUndefined};
    for (std::size_t i = 0; i < cmds_.size(); ++i) {
        auto slot = std::make_unique<Slot>();
        // Direct: the linear image's rows are the XImage's, so the XImage is as wide as a row
        // holds pixels and only the frame's columns are put.
        std::optional<::vk::raii::Image> linear;
        std::size_t rowPixels = extent_.width, bytes = 0;
        if (direct_) {
            linear.emplace(context_.device, linearInfo);
            const ::vk::SubresourceLayout layout = linear->getSubresourceLayout(
                {.aspectMask = ::vk::ImageAspectFlagBits::eColor, .mipLevel = 0, .arrayLayer = 0});
            if (layout.offset != 0 || layout.rowPitch % 4 != 0)
                throwDevice("window: a linear image's rows start at byte " +
                            std::to_string(layout.offset) + " every " +
                            std::to_string(layout.rowPitch) + " bytes, which no XImage describes");
            rowPixels = std::size_t(layout.rowPitch / 4);
            bytes = std::size_t(linear->getMemoryRequirements().size);
        } else {
            slot->image =
                vk::createImage(context_, {.format = format_, .extent = extent_, .usage = usage});
        }
        if (x.shm)
            slot->ximage = XShmCreateImage(x.display, x.visual, unsigned(x.depth), ZPixmap, nullptr,
                                           nullptr, unsigned(rowPixels), extent_.height);
        else
            slot->ximage = XCreateImage(x.display, x.visual, unsigned(x.depth), ZPixmap, 0, nullptr,
                                        unsigned(rowPixels), extent_.height, 32, 0);
        if (!slot->ximage) throwIo("window: Xlib cannot describe a frame's image");
        const std::size_t pitch = std::size_t(slot->ximage->bytes_per_line);
        if (pitch != rowPixels * 4)
            throwIo("window: an XImage row of " + std::to_string(pitch) + " bytes for " +
                    std::to_string(rowPixels) + " pixels");
        bytes = roundUp(std::max(bytes, pitch * extent_.height), std::size_t(hostAlignment_));
        slot->host = std::make_unique<HostMemory>(x, bytes, std::size_t(hostAlignment_));
        slot->ximage->data = static_cast<char*>(slot->host->data);
        if (x.shm) slot->ximage->obdata = reinterpret_cast<char*>(&slot->host->info);

        ::vk::raii::Buffer buffer{nullptr};
        std::uint32_t accepted = 0;
        if (linear) {
            accepted = linear->getMemoryRequirements().memoryTypeBits;
        } else {
            const ::vk::ExternalMemoryBufferCreateInfo external{.handleTypes = kHost};
            buffer =
                context_.device.createBuffer({.pNext = &external,
                                              .size = bytes,
                                              .usage = ::vk::BufferUsageFlagBits::eTransferDst});
            accepted = buffer.getMemoryRequirements().memoryTypeBits;
        }
        const auto pointer =
            context_.device.getMemoryHostPointerPropertiesEXT(kHost, slot->host->data);
        const std::uint32_t types = accepted & pointer.memoryTypeBits;
        using Flag = ::vk::MemoryPropertyFlagBits;
        // Coherent: the X server reads the bytes once the fence has signalled, with no flush.
        std::uint32_t type = 0;
        try {
            type = vk::findMemoryType(context_, types, Flag::eHostVisible | Flag::eHostCoherent);
        } catch (const Error&) {
            throwDevice(std::string(context_.properties.deviceName.data()) +
                        " imports host memory only into memory types that are not host coherent");
        }
        const ::vk::ImportMemoryHostPointerInfoEXT import{.handleType = kHost,
                                                          .pHostPointer = slot->host->data};
        slot->imported = context_.device.allocateMemory(
            {.pNext = &import, .allocationSize = bytes, .memoryTypeIndex = type});
        if (linear) {
            linear->bindMemory(*slot->imported, 0);
            slot->shared.desc = {.format = encodings[0],
                                 .extent = extent_,
                                 .usage = usage,
                                 .flags = ::vk::ImageCreateFlagBits::eMutableFormat};
            auto view = [&](::vk::Format format) {
                return context_.device.createImageView(
                    {.image = **linear,
                     .viewType = ::vk::ImageViewType::e2D,
                     .format = format,
                     .subresourceRange = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                          .levelCount = 1,
                                          .layerCount = 1}});
            };
            slot->shared.view = view(encodings[0]);
            slot->sharedSrgb = view(encodings[1]);
            slot->shared.image = std::move(*linear);
        } else {
            buffer.bindMemory(*slot->imported, 0);
            slot->buffer = std::move(buffer);
        }
        slots_.push_back(std::move(slot));
    }
    if (x.shm) {
        // The server maps a segment's pages, and the window's memory at a new size, at its first
        // put: ~25 ms of page faults at 1280x720 that would fall in the first frames. A put that
        // changes no pixel takes them here, where the images are made.
        for (const auto& slot : slots_)
            XShmPutImage(x.display, x.window, x.unchanged, slot->ximage, 0, 0, 0, 0, extent_.width,
                         extent_.height, False);
        XSync(x.display, False);
    }
    srgb_ = srgb;
    stale_ = false;
    shotSlot_ = -1;
    if (log_)
        log_("shm presenter: " + std::to_string(extent_.width) + "x" +
             std::to_string(extent_.height) + " " + ::vk::to_string(format_) + ", " +
             std::to_string(slots_.size()) + " images " +
             (x.shm ? "in shared memory" : "for XPutImage") + ", " +
             std::to_string(segmentsHeld()) + " segments held");
    return true;
}

std::optional<Frame> ShmPresenter::begin(int number, bool screenshot) {
    const int slot = number % int(slots_.size());
    Slot& s = *slots_[std::size_t(slot)];
    const ::vk::raii::Fence& fence = fences_[std::size_t(slot)];
    clock_.mark();
    vk::waitFrame(context_, fence);
    clock_.lap(Fence);
    // The test faults of the swapchain's acquire, where this presenter takes its image: out of
    // date recreates the images, an error ends the loop as a lost surface would.
    if (faults_.outOfDateAt.erase(number) > 0) {
        stale_ = true;
        return std::nullopt;
    }
    if (number == faults_.acquireErrorAt)
        throwIo("window: frame " + std::to_string(number) +
                " found no image to draw into (--test-faults acquire-error)");
    waitForCompletion(s); // the server has read what the slot put last
    clock_.lap(Completion);
    context_.device.resetFences(*fence);
    const auto& cmd = cmds_[std::size_t(slot)];
    cmd.reset();
    cmd.begin({.flags = ::vk::CommandBufferUsageFlagBits::eOneTimeSubmit});
    const vk::Image& target = direct_ ? s.shared : s.image;
    // Direct, the image has a view in each encoding: the frame's, and its sibling.
    const ::vk::ImageView unorm = *target.view;
    const ::vk::ImageView srgb = direct_ ? *s.sharedSrgb : ::vk::ImageView{};
    return Frame{.cmd = cmd,
                 .slot = slot,
                 .image = std::uint32_t(slot),
                 .target = {.image = *target.image,
                            .view = direct_ && srgb_ ? srgb : unorm,
                            .siblingView = !direct_ ? ::vk::ImageView{}
                                           : srgb_  ? unorm
                                                    : srgb},
                 .after = direct_ ? vk::ImageState::HostRead : vk::ImageState::TransferSrc,
                 .screenshot = screenshot};
}

void ShmPresenter::present(const Frame& frame) {
    clock_.lap(Record);
    Slot& s = *slots_[std::size_t(frame.slot)];
    const auto& cmd = frame.cmd;
    if (!direct_) {
        // A copy, not a blit: the codes exactly as rendered, in the rows the XImage describes.
        cmd.copyImageToBuffer(
            *s.image.image, ::vk::ImageLayout::eTransferSrcOptimal, *s.buffer,
            ::vk::BufferImageCopy{
                .bufferRowLength = std::uint32_t(s.ximage->bytes_per_line / 4),
                .imageSubresource = {.aspectMask = ::vk::ImageAspectFlagBits::eColor,
                                     .layerCount = 1},
                .imageExtent = {extent_.width, extent_.height, 1}});
        vk::memoryBarrier(cmd, vk::MemoryState::TransferWrite, vk::MemoryState::HostRead);
    }
    cmd.end();
    const ::vk::raii::Fence& fence = fences_[std::size_t(frame.slot)];
    const ::vk::CommandBufferSubmitInfo cmdInfo{.commandBuffer = *cmd};
    context_.queue.submit2(
        ::vk::SubmitInfo2{.commandBufferInfoCount = 1, .pCommandBufferInfos = &cmdInfo}, *fence);
    // The server reads the memory as soon as the request arrives: the frame must be in it.
    vk::waitFrame(context_, fence);
    clock_.lap(Render);
    X11& x = *x11_;
    if (x.shm) {
        XShmPutImage(x.display, x.window, x.gc, s.ximage, 0, 0, 0, 0, extent_.width, extent_.height,
                     True);
        s.awaiting = true;
    } else { // Xlib has written the whole image to the socket when this returns
        XPutImage(x.display, x.window, x.gc, s.ximage, 0, 0, 0, 0, extent_.width, extent_.height);
    }
    XFlush(x.display);
    clock_.lap(Put);
    // With vsync the frame is on screen before the next begins, as a FIFO swapchain's acquire
    // waits for the server on this path; without it the server copies frame N while N+1 is
    // drawn, and a slot waits only for its own previous put.
    if (vsync_) {
        if (x.shm)
            waitForCompletion(s);
        else
            XSync(x.display, False);
    }
    clock_.lap(Sync);
    clock_.endFrame();
    if (frame.screenshot) shotSlot_ = frame.slot;
}

image::Image8 ShmPresenter::screenshot() {
    if (shotSlot_ < 0) throw std::logic_error("presenter: no screenshot frame");
    // present() has waited for the frame; the server only reads the memory.
    const Slot& s = *slots_[std::size_t(shotSlot_)];
    const int w = int(extent_.width), h = int(extent_.height);
    const std::size_t pitch = std::size_t(s.ximage->bytes_per_line);
    image::Image8 codes{w, h, std::vector<std::uint8_t>(std::size_t(w) * h * 4)};
    const auto* bytes = static_cast<const std::uint8_t*>(s.host->data);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint8_t* bgra = bytes + std::size_t(y) * pitch + std::size_t(x) * 4;
            std::uint8_t* rgba = &codes.rgba[(std::size_t(y) * w + x) * 4];
            rgba[0] = bgra[2];
            rgba[1] = bgra[1];
            rgba[2] = bgra[0];
            rgba[3] = bgra[3];
        }
    return codes;
}

} // namespace halfway::present
