/*
 * A plain C co-simulation master for the platform checks of the native FMUs
 * (twin.fmu.platforms, tests/test_fmu_platforms.py): it loads an FMU's shared library, runs one
 * job and writes what it read. The same file builds for every platform:
 *
 *   - Windows (x86_64-windows-gnu, run under wine): freestanding, kernel32 only
 *     (LoadLibraryA, GetProcAddress, ReadFile, WriteFile, HeapAlloc), so zig
 *     builds it in a second with no C runtime to compile first;
 *   - Linux and others (aarch64-linux under qemu, linux64 under an old glibc):
 *     dlopen and stdio, dynamically linked so that it loads the FMU's .so.
 *
 * Job (job.bin in the working directory, little-endian):
 *   "TWINJOB1", u32 fmi (2 or 3), u32 n_set, u32 n_in, u32 n_out, u32 n_rows,
 *   f64 start, f64 step, u32 len + library path (NUL-terminated), u32 len + token,
 *   n_set x (u32 type, u32 vr, f64 value)   values set in Initialization Mode,
 *   n_in x (u32 type, u32 vr), n_out x (u32 type, u32 vr), n_rows x n_in f64 inputs;
 * type 0 Real/Float64, 1 Integer/Int32, 2 Boolean.
 *
 * Run, as fmpy's simulate_fmu does: instantiate, enter Initialization Mode, set the
 * values and row 0's inputs, exit, read row 0; then for k = 1 .. n_rows - 1 set row
 * k - 1's inputs, doStep(t_(k-1), step), read row k.
 *
 * Result (result.bin): "TWINRES1", u32 n_rows, u32 n_out, then per row f64 the
 * worst status of its calls and n_out f64 values. Exit 0, or 2 to 9 naming what
 * failed before the run (no file, no library, a missing function, ...).
 */

#ifdef _WIN32
typedef void *HANDLE;
__declspec(dllimport) void *__stdcall LoadLibraryA(const char *name);
__declspec(dllimport) void *__stdcall GetProcAddress(void *module, const char *name);
__declspec(dllimport) HANDLE __stdcall CreateFileA(const char *name, unsigned long access,
                                                   unsigned long share, void *security,
                                                   unsigned long creation, unsigned long flags,
                                                   HANDLE template_file);
__declspec(dllimport) int __stdcall ReadFile(HANDLE file, void *buffer, unsigned long n,
                                             unsigned long *done, void *overlapped);
__declspec(dllimport) int __stdcall WriteFile(HANDLE file, const void *buffer, unsigned long n,
                                              unsigned long *done, void *overlapped);
__declspec(dllimport) int __stdcall CloseHandle(HANDLE file);
__declspec(dllimport) HANDLE __stdcall GetProcessHeap(void);
__declspec(dllimport) void *__stdcall HeapAlloc(HANDLE heap, unsigned long flags,
                                                unsigned long long n);
__declspec(dllimport) int __stdcall HeapFree(HANDLE heap, unsigned long flags, void *p);
__declspec(dllimport) HANDLE __stdcall GetStdHandle(unsigned long which);
__declspec(dllimport) void __stdcall ExitProcess(unsigned code);
typedef unsigned long long size_t;
#define NULL ((void *)0)

static void *alloc(size_t n) { return HeapAlloc(GetProcessHeap(), 8 /* zero */, n ? n : 1); }
static void release(void *p) { if (p) HeapFree(GetProcessHeap(), 0, p); }
static void *calloc_cb(size_t n, size_t size) { return alloc(n * size); }
static void *open_library(const char *path) { return LoadLibraryA(path); }
static void *symbol(void *library, const char *name) { return GetProcAddress(library, name); }

/* no C runtime: the compiler may still emit calls to these */
void *memset(void *p, int c, size_t n)
{
    unsigned char *b = (unsigned char *)p;
    while (n--)
        *b++ = (unsigned char)c;
    return p;
}
void *memcpy(void *to, const void *from, size_t n)
{
    unsigned char *t = (unsigned char *)to;
    const unsigned char *f = (const unsigned char *)from;
    while (n--)
        *t++ = *f++;
    return to;
}

static unsigned char *read_all(const char *path, size_t *size)
{
    HANDLE f = CreateFileA(path, 0x80000000ul /* read */, 1, NULL, 3 /* existing */, 0, NULL);
    unsigned char *data;
    unsigned long done = 0;
    if (f == (HANDLE)(long long)-1)
        return NULL;
    data = (unsigned char *)alloc(1 << 24);
    if (!ReadFile(f, data, 1 << 24, &done, NULL)) {
        CloseHandle(f);
        return NULL;
    }
    CloseHandle(f);
    *size = done;
    return data;
}

static int write_all(const char *path, const unsigned char *data, size_t size)
{
    HANDLE f = CreateFileA(path, 0x40000000ul /* write */, 0, NULL, 2 /* always */, 0, NULL);
    unsigned long done = 0;
    int ok;
    if (f == (HANDLE)(long long)-1)
        return 0;
    ok = WriteFile(f, data, (unsigned long)size, &done, NULL) && done == size;
    CloseHandle(f);
    return ok;
}

static void say(const char *text)
{
    unsigned long done, n = 0;
    while (text[n])
        ++n;
    WriteFile(GetStdHandle((unsigned long)-12), text, n, &done, NULL);
}
#else
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void *alloc(size_t n) { return calloc(1, n ? n : 1); }
static void release(void *p) { free(p); }
static void *calloc_cb(size_t n, size_t size) { return calloc(n, size); }
static void *open_library(const char *path)
{
    void *library = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!library)
        fprintf(stderr, "dlopen: %s\n", dlerror());
    return library;
}
static void *symbol(void *library, const char *name) { return dlsym(library, name); }

static unsigned char *read_all(const char *path, size_t *size)
{
    FILE *f = fopen(path, "rb");
    unsigned char *data;
    if (!f)
        return NULL;
    data = (unsigned char *)alloc(1 << 24);
    *size = fread(data, 1, 1 << 24, f);
    fclose(f);
    return data;
}

static int write_all(const char *path, const unsigned char *data, size_t size)
{
    FILE *f = fopen(path, "wb");
    int ok;
    if (!f)
        return 0;
    ok = fwrite(data, 1, size, f) == size;
    return fclose(f) == 0 && ok;
}

static void say(const char *text) { fputs(text, stderr); }
#endif

/* --- the FMI types this master needs (fmi2Functions.h / fmi3Functions.h, abridged) ------ */
typedef void (*logger2)(void *env, const char *instance, int status, const char *category,
                        const char *message, ...);
typedef struct {
    logger2 logger;
    void *(*allocate)(size_t, size_t);
    void (*free)(void *);
    void *step_finished;
    void *environment;
} callbacks2;
typedef void (*logger3)(void *env, int status, const char *category, const char *message);

typedef void *(*instantiate2_t)(const char *, int, const char *, const char *,
                                const callbacks2 *, int, int);
typedef int (*setup2_t)(void *, int, double, double, int, double);
typedef int (*phase_t)(void *);
typedef int (*access2_t)(void *, const unsigned *, size_t, void *);
typedef int (*step2_t)(void *, double, double, int);
typedef void (*free_t)(void *);
typedef void *(*instantiate3_t)(const char *, const char *, const char *, int, int, int, int,
                                const unsigned *, size_t, void *, logger3, void *);
typedef int (*enter3_t)(void *, int, double, double, int, double);
typedef int (*access3_t)(void *, const unsigned *, size_t, void *, size_t);
typedef int (*step3_t)(void *, double, double, int, int *, int *, int *, double *);

typedef struct {
    int fmi;
    void *c;
    access2_t get2[3], set2[3];
    access3_t get3[3], set3[3];
    step2_t step2;
    step3_t step3;
} fmu;

static void log2_cb(void *env, const char *instance, int status, const char *category,
                    const char *message, ...)
{
    (void)env, (void)instance, (void)category;
    if (status >= 2) { /* discard, error, fatal: say why */
        say(message);
        say("\n");
    }
}

static void log3_cb(void *env, int status, const char *category, const char *message)
{
    log2_cb(env, "", status, category, message);
}

/* --- the job --------------------------------------------------------------------------- */
static const unsigned char *cursor;

static unsigned u32(void)
{
    unsigned v = (unsigned)cursor[0] | (unsigned)cursor[1] << 8 | (unsigned)cursor[2] << 16
                 | (unsigned)cursor[3] << 24;
    cursor += 4;
    return v;
}

static double f64(void)
{
    double v;
    memcpy(&v, cursor, 8);
    cursor += 8;
    return v;
}

static const char *text(void)
{
    const unsigned n = u32();
    const char *s = (const char *)cursor;
    cursor += n;
    return s;
}

static int worse(int a, int b) { return a > b ? a : b; }

/* one value of type t (0 real, 1 integer, 2 boolean) */
static int access_one(fmu *f, int set, unsigned type, unsigned vr, double *value)
{
    double real = *value;
    int integer = (int)*value, status;
    unsigned char boolean = *value != 0.0;
    void *p = type == 0 ? (void *)&real : type == 1 ? (void *)&integer : (void *)&boolean;
    if (f->fmi == 2) {
        if (type == 2)
            p = &integer; /* fmi2Boolean is an int */
        status = (set ? f->set2 : f->get2)[type](f->c, &vr, 1, p);
    } else {
        status = (set ? f->set3 : f->get3)[type](f->c, &vr, 1, p, 1);
    }
    if (!set)
        *value = type == 0 ? real : type == 1 ? (double)integer
                                              : (f->fmi == 2 ? (double)(integer != 0)
                                                             : (double)boolean);
    return status;
}

static int run(void)
{
    static const char *names2[3] = {"Real", "Integer", "Boolean"};
    static const char *names3[3] = {"Float64", "Int32", "Boolean"};
    size_t size = 0, k, i, n_set, n_in, n_out, n_rows;
    unsigned char *job = read_all("job.bin", &size), *out;
    const unsigned char *set_spec, *in_spec, *out_spec;
    const unsigned char *inputs;
    double start, step, *row;
    const char *library_path, *token;
    void *library;
    fmu f;
    char name[32];
    int status;
    for (i = 0; i < 8; ++i)
        if (!job || size < 8 || job[i] != (unsigned char)"TWINJOB1"[i])
            return 2;
    cursor = job + 8;
    f.fmi = (int)u32();
    n_set = u32(), n_in = u32(), n_out = u32(), n_rows = u32();
    start = f64(), step = f64();
    library_path = text(), token = text();
    set_spec = cursor;
    cursor += 16 * n_set;
    in_spec = cursor;
    cursor += 8 * n_in;
    out_spec = cursor;
    cursor += 8 * n_out;
    inputs = cursor;
    library = open_library(library_path);
    if (!library)
        return 3;
    for (i = 0; i < 3; ++i) {
        const char *t = f.fmi == 2 ? names2[i] : names3[i];
        size_t j = 0, m;
        const char *prefix = f.fmi == 2 ? "fmi2Get" : "fmi3Get";
        for (m = 0; prefix[m]; ++m)
            name[j++] = prefix[m];
        for (m = 0; t[m]; ++m)
            name[j++] = t[m];
        name[j] = 0;
        if (f.fmi == 2)
            f.get2[i] = (access2_t)symbol(library, name);
        else
            f.get3[i] = (access3_t)symbol(library, name);
        name[4] = 'S';
        if (f.fmi == 2)
            f.set2[i] = (access2_t)symbol(library, name);
        else
            f.set3[i] = (access3_t)symbol(library, name);
        if (f.fmi == 2 ? !(f.get2[i] && f.set2[i]) : !(f.get3[i] && f.set3[i]))
            return 4;
    }
    out = (unsigned char *)alloc(16 + 8 * n_rows * (n_out + 1));
    memcpy(out, "TWINRES1", 8);
    out[8] = (unsigned char)n_rows, out[9] = (unsigned char)(n_rows >> 8);
    out[10] = (unsigned char)(n_rows >> 16), out[11] = (unsigned char)(n_rows >> 24);
    out[12] = (unsigned char)n_out, out[13] = (unsigned char)(n_out >> 8);
    out[14] = out[15] = 0;
    row = (double *)(out + 16);
    if (f.fmi == 2) {
        callbacks2 cb;
        instantiate2_t instantiate = (instantiate2_t)symbol(library, "fmi2Instantiate");
        setup2_t setup = (setup2_t)symbol(library, "fmi2SetupExperiment");
        phase_t enter = (phase_t)symbol(library, "fmi2EnterInitializationMode");
        f.step2 = (step2_t)symbol(library, "fmi2DoStep");
        if (!instantiate || !setup || !enter || !f.step2)
            return 5;
        cb.logger = log2_cb, cb.allocate = calloc_cb, cb.free = release;
        cb.step_finished = NULL, cb.environment = NULL;
        f.c = instantiate("master", 1 /* co-simulation */, token, "", &cb, 0, 0);
        if (!f.c)
            return 6;
        status = worse(setup(f.c, 0, 0.0, start, 0, 0.0), enter(f.c));
    } else {
        instantiate3_t instantiate =
            (instantiate3_t)symbol(library, "fmi3InstantiateCoSimulation");
        enter3_t enter = (enter3_t)symbol(library, "fmi3EnterInitializationMode");
        f.step3 = (step3_t)symbol(library, "fmi3DoStep");
        if (!instantiate || !enter || !f.step3)
            return 5;
        f.c = instantiate("master", token, "", 0, 0, 0, 0, NULL, 0, NULL, log3_cb, NULL);
        if (!f.c)
            return 6;
        status = enter(f.c, 0, 0.0, start, 0, 0.0);
    }
    for (i = 0; i < n_set; ++i) {
        const unsigned char *e = set_spec + 16 * i;
        double value;
        cursor = e;
        {
            const unsigned type = u32(), vr = u32();
            value = f64();
            status = worse(status, access_one(&f, 1, type, vr, &value));
        }
    }
    for (k = 0; k < n_rows; ++k) {
        const unsigned char *u = inputs + 8 * (k ? k - 1 : 0) * n_in;
        double *r = row + k * (n_out + 1);
        if (k > 0)
            status = 0;
        for (i = 0; i < n_in; ++i) {
            double value;
            memcpy(&value, u + 8 * i, 8);
            cursor = in_spec + 8 * i;
            {
                const unsigned type = u32(), vr = u32();
                status = worse(status, access_one(&f, 1, type, vr, &value));
            }
        }
        if (k == 0) {
            phase_t exit_init = (phase_t)symbol(library, f.fmi == 2 ? "fmi2ExitInitializationMode"
                                                                    : "fmi3ExitInitializationMode");
            if (!exit_init)
                return 5;
            status = worse(status, exit_init(f.c));
        } else if (f.fmi == 2) {
            status = worse(status, f.step2(f.c, start + (double)(k - 1) * step, step, 1));
        } else {
            int event = 0, terminate = 0, early = 0;
            double last = 0.0;
            status = worse(status, f.step3(f.c, start + (double)(k - 1) * step, step, 1, &event,
                                           &terminate, &early, &last));
        }
        for (i = 0; i < n_out; ++i) {
            double value = 0.0;
            cursor = out_spec + 8 * i;
            {
                const unsigned type = u32(), vr = u32();
                status = worse(status, access_one(&f, 0, type, vr, &value));
            }
            r[1 + i] = value;
        }
        r[0] = (double)status;
    }
    {
        free_t free_instance = (free_t)symbol(library, f.fmi == 2 ? "fmi2FreeInstance"
                                                                  : "fmi3FreeInstance");
        if (free_instance)
            free_instance(f.c);
    }
    if (!write_all("result.bin", out, 16 + 8 * n_rows * (n_out + 1)))
        return 7;
    release(out);
    release(job);
    return 0;
}

#ifdef _WIN32
void start(void) { ExitProcess((unsigned)run()); }
#else
int main(void) { return run(); }
#endif
