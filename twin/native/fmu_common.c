/*
 * The FMI-version-independent half of an FMU: instances, checked get/set by
 * value reference, lazy outputs, the life cycle, logging categories and FMU
 * states (see fmu_model.h).
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fmu_model.h"

static const char *const TYPE_NAMES[] = {"Real (Float64)", "Integer (Int32)", "Boolean"};

/* The categories of modelDescription.xml, in FMU_LOG_* bit order. */
static const char *const CATEGORIES[] = {"logEvents", "logStatusWarning", "logStatusError"};
#define CATEGORY_COUNT 3

/* |t - time| within this fraction of max(1, |time|) counts as the current time: masters
 * compute t as start + k h or as a running sum, which differ by a few ulps. */
#define TIME_RTOL 1e-9

static unsigned category_bit(const char *category)
{
    unsigned i;
    for (i = 0; i < CATEGORY_COUNT; ++i)
        if (category && strcmp(category, CATEGORIES[i]) == 0)
            return 1u << i;
    return 0;
}

void fmu_log(fmu_instance *inst, fmu_status status, const char *category, const char *format, ...)
{
    char message[2048];
    va_list args;
    if (!inst || !inst->log || !(inst->categories & category_bit(category)))
        return;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    inst->log(inst->log_env, inst->name, status, category, message);
}

fmu_status fmu_unsupported(fmu_instance *inst, const char *function)
{
    fmu_log(inst, FMU_ERROR, "logStatusError", "%s is not supported by this co-simulation FMU",
            function);
    return FMU_ERROR;
}

fmu_status fmu_set_debug_logging(fmu_instance *inst, int on, size_t n,
                                 const char *const categories[])
{
    size_t i;
    unsigned named = 0;
    if (n == 0) {
        inst->categories = on ? FMU_LOG_ALL : 0u;
        return FMU_OK;
    }
    for (i = 0; i < n; ++i) {
        const unsigned bit = category_bit(categories ? categories[i] : NULL);
        if (!bit) {
            fmu_log(inst, FMU_ERROR, "logStatusError",
                    "setDebugLogging: categories[%lu] = \"%s\" is not a log category of this FMU "
                    "(logEvents, logStatusWarning, logStatusError)", (unsigned long)i,
                    categories && categories[i] ? categories[i] : "(null)");
            return FMU_ERROR;
        }
        named |= bit;
    }
    inst->categories = on ? named : (inst->categories & ~named);
    return FMU_OK;
}

static void set_start_values(fmu_instance *inst)
{
    size_t i;
    for (i = 0; i < FMU_VARIABLE_COUNT; ++i)
        inst->s.values[i] = fmu_variables[i].start;
    inst->s.time = 0.0;
    inst->s.phase = FMU_INSTANTIATED;
    inst->s.dirty = 1;
}

fmu_instance *fmu_instantiate(const char *name, const char *token, fmu_logger log,
                              void *log_env, int logging_on)
{
    fmu_instance *inst = (fmu_instance *)calloc(1, sizeof *inst);
    const char *label = name ? name : "";
    if (!inst)
        return NULL;
    inst->log = log;
    inst->log_env = log_env;
    /* warnings and errors are logged unless the importer turns them off (setDebugLogging);
     * loggingOn adds the events */
    inst->categories = logging_on ? FMU_LOG_ALL : (FMU_LOG_WARNING | FMU_LOG_ERROR);
    inst->name = (char *)malloc(strlen(label) + 1);
    if (!inst->name) {
        free(inst);
        return NULL;
    }
    strcpy(inst->name, label);
    if (token && strcmp(token, fmu_token) != 0) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "%s: the importer's GUID/instantiation token %s is not this FMU's %s "
                "(modelDescription.xml and binary from different builds?)",
                fmu_model_identifier, token, fmu_token);
        fmu_free(inst);
        return NULL;
    }
    set_start_values(inst);
    if (fmu_model_new(inst) != 0) {
        fmu_log(inst, FMU_ERROR, "logStatusError", "%s: out of memory", fmu_model_identifier);
        fmu_free(inst);
        return NULL;
    }
    return inst;
}

void fmu_free(fmu_instance *inst)
{
    if (!inst)
        return;
    fmu_model_free(inst);
    free(inst->name);
    free(inst);
}

fmu_status fmu_reset(fmu_instance *inst)
{
    set_start_values(inst);
    fmu_model_reset(inst);
    return FMU_OK;
}

#ifdef FMU_VR_TIME
static void set_time(fmu_instance *inst, double t)
{
    inst->s.time = t;
    inst->s.values[FMU_VR_TIME] = t;
}
#else
static void set_time(fmu_instance *inst, double t)
{
    inst->s.time = t;
}
#endif

fmu_status fmu_enter_initialization(fmu_instance *inst, double start_time)
{
    if (inst->s.phase != FMU_INSTANTIATED) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "enterInitializationMode is only allowed once, right after instantiation");
        return FMU_ERROR;
    }
    if (!isfinite(start_time)) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "enterInitializationMode: the start time must be finite (got %g)", start_time);
        return FMU_ERROR;
    }
    set_time(inst, start_time);
    inst->s.phase = FMU_INITIALIZATION;
    inst->s.dirty = 1;
    return FMU_OK;
}

/* The outputs for the values set so far, at the current time. */
static fmu_status compute(fmu_instance *inst)
{
    inst->s.dirty = 0;
    return fmu_model_update(inst, inst->s.time, inst->s.time);
}

fmu_status fmu_exit_initialization(fmu_instance *inst)
{
    if (inst->s.phase != FMU_INITIALIZATION) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "exitInitializationMode called outside initialization mode");
        return FMU_ERROR;
    }
    inst->s.phase = FMU_STEPPING;
    return compute(inst);
}

fmu_status fmu_do_step(fmu_instance *inst, double time, double step)
{
    const double now = inst->s.time;
    if (inst->s.phase != FMU_STEPPING) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "doStep is only allowed after exitInitializationMode and before terminate");
        return FMU_ERROR;
    }
    if (!(isfinite(step) && step > 0.0)) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "doStep(%.17g, %g): the communication step size must be finite and > 0", time,
                step);
        return FMU_ERROR;
    }
    if (!(isfinite(time) && fabs(time - now) <= TIME_RTOL * (fabs(now) > 1.0 ? fabs(now) : 1.0))) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "doStep(%.17g, %g): the communication point must be the FMU's current time "
                "%.17g s (the last step's end, or the start time)", time, step, now);
        return FMU_ERROR;
    }
    if (!isfinite(time + step)) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "doStep(%.17g, %g): the step's end is not a finite time", time, step);
        return FMU_ERROR;
    }
    set_time(inst, time + step);
    inst->s.dirty = 0;
    return fmu_model_update(inst, time, time + step);
}

fmu_status fmu_terminate(fmu_instance *inst)
{
    inst->s.phase = FMU_TERMINATED;
    return FMU_OK;
}

static fmu_status check_vr(fmu_instance *inst, unsigned vr, fmu_type type, const char *what)
{
    if (vr >= FMU_VARIABLE_COUNT) {
        fmu_log(inst, FMU_ERROR, "logStatusError", "%s: no variable has value reference %u",
                what, vr);
        return FMU_ERROR;
    }
    if (fmu_variables[vr].type != type) {
        fmu_log(inst, FMU_ERROR, "logStatusError", "%s: variable %s (value reference %u) is %s",
                what, fmu_variables[vr].name, vr, TYPE_NAMES[fmu_variables[vr].type]);
        return FMU_ERROR;
    }
    return FMU_OK;
}

fmu_status fmu_get(fmu_instance *inst, const unsigned *vr, size_t n, fmu_type type, double *out)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        if (check_vr(inst, vr[i], type, "get") != FMU_OK)
            return FMU_ERROR;
        /* lazily, as the Reference-FMUs: the outputs for the inputs set so far (a warning the
         * computation finds is logged, and returned by doStep / exitInitializationMode) */
        if (inst->s.dirty && fmu_variables[vr[i]].causality == FMU_OUTPUT
            && (inst->s.phase == FMU_INITIALIZATION || inst->s.phase == FMU_STEPPING))
            (void)compute(inst);
        out[i] = inst->s.values[vr[i]];
    }
    return FMU_OK;
}

fmu_status fmu_set(fmu_instance *inst, const unsigned *vr, size_t n, fmu_type type,
                   const double *in)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        const fmu_variable *v;
        if (check_vr(inst, vr[i], type, "set") != FMU_OK)
            return FMU_ERROR;
        v = &fmu_variables[vr[i]];
        if (v->causality != FMU_PARAMETER && v->causality != FMU_INPUT) {
            fmu_log(inst, FMU_ERROR, "logStatusError",
                    "set: %s is an %s; only parameters and inputs can be set", v->name,
                    v->causality == FMU_OUTPUT ? "output" : "independent variable");
            return FMU_ERROR;
        }
        inst->s.values[vr[i]] = type == FMU_BOOLEAN ? (in[i] != 0.0) : in[i];
        inst->s.dirty = 1;
    }
    return FMU_OK;
}

fmu_state *fmu_state_new(const fmu_instance *inst)
{
    fmu_state *state = (fmu_state *)malloc(sizeof *state);
    if (state)
        memcpy(state, &inst->s, sizeof *state);
    return state;
}

fmu_status fmu_state_save(const fmu_instance *inst, fmu_state *state)
{
    memcpy(state, &inst->s, sizeof *state);
    return FMU_OK;
}

fmu_status fmu_state_restore(fmu_instance *inst, const fmu_state *state)
{
    memcpy(&inst->s, state, sizeof *state);
    return FMU_OK;
}

/* --- serialised states ------------------------------------------------------------------ */

#define CHECK_BYTES 4
#define SUM_BYTES 8
#define HEADER_BYTES (CHECK_BYTES + SUM_BYTES)

size_t fmu_state_size(void)
{
    return HEADER_BYTES + sizeof(fmu_state);
}

/* 64-bit FNV-1a of n bytes, continuing from hash */
static unsigned long long fnv1a(unsigned long long hash, const unsigned char *bytes, size_t n)
{
    size_t i;
    for (i = 0; i < n; ++i)
        hash = (hash ^ bytes[i]) * 1099511628211ull;
    return hash;
}

/* The check word: this FMU's token and the state's size (another model or build differs). */
static unsigned long state_check(void)
{
    unsigned long long hash = fnv1a(14695981039346656037ull, (const unsigned char *)fmu_token,
                                    strlen(fmu_token));
    const unsigned long size = (unsigned long)sizeof(fmu_state);
    unsigned char bytes[4];
    bytes[0] = (unsigned char)size, bytes[1] = (unsigned char)(size >> 8);
    bytes[2] = (unsigned char)(size >> 16), bytes[3] = (unsigned char)(size >> 24);
    return (unsigned long)(fnv1a(hash, bytes, 4) & 0xffffffffull);
}

static void put_le(unsigned char *bytes, unsigned long long value, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        bytes[i] = (unsigned char)(value >> (8 * i));
}

static unsigned long long get_le(const unsigned char *bytes, int n)
{
    unsigned long long value = 0;
    int i;
    for (i = n - 1; i >= 0; --i)
        value = (value << 8) | bytes[i];
    return value;
}

fmu_status fmu_state_serialize(fmu_instance *inst, const fmu_state *state, unsigned char *bytes,
                               size_t size)
{
    if (!state || !bytes || size < fmu_state_size()) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "serialize: %lu bytes given, a state of this FMU needs %lu",
                (unsigned long)size, (unsigned long)fmu_state_size());
        return FMU_ERROR;
    }
    memcpy(bytes + HEADER_BYTES, state, sizeof *state);
    put_le(bytes, state_check(), CHECK_BYTES);
    put_le(bytes + CHECK_BYTES,
           fnv1a(14695981039346656037ull, bytes + HEADER_BYTES, sizeof *state), SUM_BYTES);
    return FMU_OK;
}

/* 1 if the common half of a state is one this FMU can have made */
static int state_valid(const fmu_state *s)
{
    return isfinite(s->time) && s->phase >= FMU_INSTANTIATED && s->phase <= FMU_FAILED
           && (s->dirty == 0 || s->dirty == 1) && fmu_model_state_valid(&s->model);
}

fmu_status fmu_state_deserialize(fmu_instance *inst, const unsigned char *bytes, size_t size,
                                 fmu_state **state)
{
    fmu_state copy;
    if (!bytes || !state || size != fmu_state_size()) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "deserialize: %lu bytes given, a state of this FMU has %lu",
                (unsigned long)size, (unsigned long)fmu_state_size());
        return FMU_ERROR;
    }
    if (get_le(bytes, CHECK_BYTES) != state_check()) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "deserialize: not a state of this FMU (another model or build)");
        return FMU_ERROR;
    }
    if (get_le(bytes + CHECK_BYTES, SUM_BYTES)
        != fnv1a(14695981039346656037ull, bytes + HEADER_BYTES, sizeof copy)) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "deserialize: the state's checksum does not match its bytes (corrupted)");
        return FMU_ERROR;
    }
    memcpy(&copy, bytes + HEADER_BYTES, sizeof copy);
    if (!state_valid(&copy)) {
        fmu_log(inst, FMU_ERROR, "logStatusError",
                "deserialize: the state holds values this FMU never makes (a non-finite time or "
                "memory, or a code out of range); refused");
        return FMU_ERROR;
    }
    if (!*state)
        *state = (fmu_state *)malloc(sizeof **state);
    if (!*state) {
        fmu_log(inst, FMU_ERROR, "logStatusError", "deserialize: out of memory");
        return FMU_ERROR;
    }
    memcpy(*state, &copy, sizeof copy);
    return FMU_OK;
}
