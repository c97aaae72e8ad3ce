/* frame_timer.c: an LD_PRELOAD shim that times an unmodified GLFW/OpenGL sample
 * (LearnOpenGL's 5.1/5.2) frame by frame, so halfway can be compared with it.
 *
 * It wraps four GLFW calls of the sample:
 *   glfwCreateWindow      forces the size to LGL_WIDTH x LGL_HEIGHT (the samples hard-code 800x600);
 *   glfwMakeContextCurrent  turns vsync off and checks that the default viewport covers the
 *                         framebuffer (sets it if not);
 *   glfwGetKey            reports the key named by LGL_PRESS as pressed on frame 0 only, so the
 *                         sample's own toggle (Blinn, gamma) flips exactly once;
 *   glfwSwapBuffers       glFinish, then records the time since the end of the previous swap
 *                         (input + clear + draws + finish; presentation excluded), then swaps.
 *                         With LGL_WINDOW=1 it records from the end of one swap to the end of
 *                         the next instead: the sample's whole loop, its swap (the copy into the
 *                         X window) included, as halfway's window times its frames.
 * After LGL_WARMUP (5) frames it records LGL_FRAMES (60), prints one JSON line on stdout and
 * exits. LGL_DUMP=FILE.ppm saves the last recorded frame (read back before its swap).
 *
 * build: gcc -O2 -shared -fPIC frame_timer.c -o frame_timer.so -ldl
 */
#define _GNU_SOURCE
#include <GLFW/glfw3.h> /* GLFW types and key codes; also GL/gl.h for GL types and enums */

#include <ctype.h>
#include <dlfcn.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

typedef GLFWwindow *(*CreateWindowFn)(int, int, const char *, GLFWmonitor *, GLFWwindow *);
typedef void (*MakeContextCurrentFn)(GLFWwindow *);
typedef int (*GetKeyFn)(GLFWwindow *, int);
typedef void (*SwapBuffersFn)(GLFWwindow *);
typedef void (*SwapIntervalFn)(int);
typedef void (*GetFramebufferSizeFn)(GLFWwindow *, int *, int *);
typedef GLFWglproc (*GetProcAddressFn)(const char *);

/* GL entry points, fetched through GLFW once a context is current (the sample links no libGL
 * symbols itself; glad loads everything the same way). */
typedef void (*GlFinishFn)(void);
typedef void (*GlGetIntegervFn)(GLenum, GLint *);
typedef void (*GlViewportFn)(GLint, GLint, GLsizei, GLsizei);
typedef void (*GlReadPixelsFn)(GLint, GLint, GLsizei, GLsizei, GLenum, GLenum, void *);
typedef void (*GlPixelStoreiFn)(GLenum, GLint);
typedef const GLubyte *(*GlGetStringFn)(GLenum);

enum { PRESS_FRAME = 0, MAX_FRAMES = 100000 };

static struct {
    int width, height;        /* forced window size; 0 = keep the sample's */
    int press_key;            /* GLFW key code to press on PRESS_FRAME; GLFW_KEY_UNKNOWN = none */
    const char *press_name;
    int warmup, frames;
    int window;               /* LGL_WINDOW=1: time swap to swap, the swap included */
    const char *dump_path;
    const char *sample;

    long frame_index;         /* swaps done so far */
    int recorded;
    double *frame_ms;
    struct timespec last_swap_end;
    char renderer[128];

    GlFinishFn finish;
} timer;

static void die(const char *message)
{
    fprintf(stderr, "frame_timer: %s\n", message);
    _exit(2);
}

static void *real_symbol(const char *name)
{
    void *symbol = dlsym(RTLD_NEXT, name);
    if (!symbol) die(dlerror());
    return symbol;
}

static int env_int(const char *name, int fallback)
{
    const char *text = getenv(name);
    if (!text || !*text) return fallback;
    char *end;
    errno = 0;
    long value = strtol(text, &end, 10);
    if (errno || *end || value < 0 || value > MAX_FRAMES) {
        fprintf(stderr, "frame_timer: bad %s=%s\n", name, text);
        _exit(2);
    }
    return (int)value;
}

/* "space", "b", "B", "7" or a GLFW key code. */
static int key_from_name(const char *name)
{
    if (!name || !*name) return GLFW_KEY_UNKNOWN;
    if (strcasecmp(name, "space") == 0) return GLFW_KEY_SPACE;
    if (strcasecmp(name, "enter") == 0) return GLFW_KEY_ENTER;
    if (name[1] == '\0' && isalpha((unsigned char)name[0])) return GLFW_KEY_A + (toupper((unsigned char)name[0]) - 'A');
    if (name[1] == '\0' && isdigit((unsigned char)name[0])) return GLFW_KEY_0 + (name[0] - '0');
    char *end;
    long code = strtol(name, &end, 10);
    if (*end == '\0' && code > 0 && code <= GLFW_KEY_LAST) return (int)code;
    fprintf(stderr, "frame_timer: unknown LGL_PRESS key '%s'\n", name);
    _exit(2);
}

/* Read the settings before main(), so a bad one fails before any window opens. */
__attribute__((constructor)) static void read_settings(void)
{
    timer.width = env_int("LGL_WIDTH", 0);
    timer.height = env_int("LGL_HEIGHT", 0);
    timer.press_name = getenv("LGL_PRESS");
    timer.press_key = key_from_name(timer.press_name);
    timer.warmup = env_int("LGL_WARMUP", 5);
    timer.frames = env_int("LGL_FRAMES", 60);
    timer.window = env_int("LGL_WINDOW", 0);
    if (timer.frames < 1) die("LGL_FRAMES must be at least 1");
    if (timer.press_key != GLFW_KEY_UNKNOWN && timer.warmup <= PRESS_FRAME)
        die("LGL_WARMUP must be at least 1 with LGL_PRESS (the toggled frame is not timed)");
    timer.dump_path = getenv("LGL_DUMP");
    timer.sample = getenv("LGL_SAMPLE");
    if (!timer.sample || !*timer.sample) timer.sample = program_invocation_short_name;
    timer.frame_ms = calloc((size_t)timer.frames, sizeof *timer.frame_ms);
    if (!timer.frame_ms) die("out of memory");
}

static void *gl_proc(const char *name)
{
    static GetProcAddressFn get_proc;
    if (!get_proc) get_proc = (GetProcAddressFn)real_symbol("glfwGetProcAddress");
    void *proc = (void *)get_proc(name);
    if (!proc) {
        fprintf(stderr, "frame_timer: no GL function %s\n", name);
        _exit(2);
    }
    return proc;
}

static double ms_between(struct timespec from, struct timespec to)
{
    return (double)(to.tv_sec - from.tv_sec) * 1e3 + (double)(to.tv_nsec - from.tv_nsec) * 1e-6;
}

static int compare_doubles(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

GLFWwindow *glfwCreateWindow(int width, int height, const char *title, GLFWmonitor *monitor, GLFWwindow *share)
{
    static CreateWindowFn real;
    if (!real) real = (CreateWindowFn)real_symbol("glfwCreateWindow");
    if (timer.width > 0) width = timer.width;
    if (timer.height > 0) height = timer.height;
    return real(width, height, title, monitor, share);
}

void glfwMakeContextCurrent(GLFWwindow *window)
{
    static MakeContextCurrentFn real;
    if (!real) real = (MakeContextCurrentFn)real_symbol("glfwMakeContextCurrent");
    real(window);
    if (!window) return;

    /* The samples never call glfwSwapInterval; make "no vsync" explicit rather than rely on
     * the driver's default (vblank_mode=0 in time_sample.sh says the same to Mesa). */
    ((SwapIntervalFn)real_symbol("glfwSwapInterval"))(0);

    /* GL's default viewport is the drawable's size at the first make-current; the samples only
     * set one from the resize callback. Check it covers the forced size, else set it. */
    int fb_width, fb_height;
    ((GetFramebufferSizeFn)real_symbol("glfwGetFramebufferSize"))(window, &fb_width, &fb_height);
    GLint viewport[4], samples = -1;
    GlGetIntegervFn get_integerv = (GlGetIntegervFn)gl_proc("glGetIntegerv");
    get_integerv(GL_VIEWPORT, viewport);
    get_integerv(GL_SAMPLES, &samples);
    const char *renderer = (const char *)((GlGetStringFn)gl_proc("glGetString"))(GL_RENDERER);
    snprintf(timer.renderer, sizeof timer.renderer, "%s", renderer ? renderer : "?");
    fprintf(stderr, "frame_timer: framebuffer %dx%d, default viewport %d,%d %dx%d, GL_SAMPLES %d, renderer %s\n",
            fb_width, fb_height, viewport[0], viewport[1], viewport[2], viewport[3], samples, timer.renderer);
    if (viewport[0] != 0 || viewport[1] != 0 || viewport[2] != fb_width || viewport[3] != fb_height) {
        ((GlViewportFn)gl_proc("glViewport"))(0, 0, fb_width, fb_height);
        fprintf(stderr, "frame_timer: viewport set to %dx%d\n", fb_width, fb_height);
    }
    timer.finish = (GlFinishFn)gl_proc("glFinish");
    clock_gettime(CLOCK_MONOTONIC, &timer.last_swap_end);
}

int glfwGetKey(GLFWwindow *window, int key)
{
    static GetKeyFn real;
    if (!real) real = (GetKeyFn)real_symbol("glfwGetKey");
    /* The samples toggle on PRESS while their latch is clear and clear it on RELEASE, and ask
     * twice per frame: answering PRESS for the whole of one frame flips the toggle once. */
    if (key == timer.press_key && key != GLFW_KEY_UNKNOWN)
        return timer.frame_index == PRESS_FRAME ? GLFW_PRESS : GLFW_RELEASE;
    return real(window, key);
}

/* Writes the back buffer (before its swap) as a binary PPM, top row first. */
static void dump_frame(GLFWwindow *window)
{
    int width, height;
    ((GetFramebufferSizeFn)real_symbol("glfwGetFramebufferSize"))(window, &width, &height);
    unsigned char *pixels = malloc((size_t)width * height * 3);
    if (!pixels) die("out of memory");
    ((GlPixelStoreiFn)gl_proc("glPixelStorei"))(GL_PACK_ALIGNMENT, 1);
    ((GlReadPixelsFn)gl_proc("glReadPixels"))(0, 0, width, height, GL_RGB, GL_UNSIGNED_BYTE, pixels);
    FILE *file = fopen(timer.dump_path, "wb");
    if (!file) {
        fprintf(stderr, "frame_timer: cannot write %s\n", timer.dump_path);
    } else {
        fprintf(file, "P6\n%d %d\n255\n", width, height);
        for (int row = height - 1; row >= 0; --row) fwrite(pixels + (size_t)row * width * 3, 3, (size_t)width, file);
        fclose(file);
    }
    free(pixels);
}

static void print_result_and_exit(GLFWwindow *window)
{
    int width, height;
    ((GetFramebufferSizeFn)real_symbol("glfwGetFramebufferSize"))(window, &width, &height);
    double sorted[timer.frames];
    memcpy(sorted, timer.frame_ms, sizeof sorted);
    qsort(sorted, (size_t)timer.frames, sizeof *sorted, compare_doubles);
    int n = timer.frames;
    double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
    double sum = 0;
    for (int i = 0; i < n; ++i) sum += sorted[i];
    printf("{\"sample\":\"%s\",\"width\":%d,\"height\":%d,\"press\":\"%s\",\"renderer\":\"%s\",\"frames\":%d,"
           "\"swap\":%s,\"frame_ms\":{\"min\":%.3f,\"median\":%.3f,\"mean\":%.3f,\"max\":%.3f}}\n",
           timer.sample, width, height, timer.press_name ? timer.press_name : "", timer.renderer, n,
           timer.window ? "true" : "false",
           sorted[0], median, sum / n, sorted[n - 1]);
    fflush(stdout);
    fflush(stderr);
    /* _exit: the sample's loop would otherwise keep rendering; nothing of it needs to run. */
    _exit(0);
}

void glfwSwapBuffers(GLFWwindow *window)
{
    static SwapBuffersFn real;
    if (!real) real = (SwapBuffersFn)real_symbol("glfwSwapBuffers");
    if (!timer.finish) die("glfwSwapBuffers before glfwMakeContextCurrent");

    /* glFinish: llvmpipe renders lazily; without it the work would land in the swap. */
    timer.finish();
    struct timespec now;
    clock_gettime(CLOCK_MONOTONIC, &now);
    const int timed = timer.frame_index >= timer.warmup;
    int last = 0;
    if (timed && !timer.window) timer.frame_ms[timer.recorded++] = ms_between(timer.last_swap_end, now);
    if (timed && timer.window && timer.recorded + 1 == timer.frames && timer.dump_path && *timer.dump_path)
        dump_frame(window);
    else if (timed && !timer.window && timer.recorded == timer.frames && timer.dump_path && *timer.dump_path)
        dump_frame(window);

    real(window);
    ++timer.frame_index;
    struct timespec swapped;
    clock_gettime(CLOCK_MONOTONIC, &swapped);
    if (timed && timer.window) timer.frame_ms[timer.recorded++] = ms_between(timer.last_swap_end, swapped);
    last = timed && timer.recorded == timer.frames;
    if (last) print_result_and_exit(window);
    timer.last_swap_end = swapped;
}
