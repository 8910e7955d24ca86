/*
 * The FMU instance shared by fmi2.c and fmi3.c, and the model interface that
 * fmu_optimizer.c and fmu_plant.c implement.
 *
 * Every variable has one value reference, its index in the variable table of
 * twin/fmu/variables.py (generated into twin_fmu_generated.c); its value lives
 * in values[vr] as a double (Integer and Boolean values are exact there).
 * Everything an FMU state must restore is in fmu_state: plain data, so a state
 * is a copy and serialising it is a memcpy (with a check word and a checksum).
 *
 * Outputs are computed lazily, as the Modelica Reference-FMUs do: a set of a
 * parameter or an input marks them stale (fmu_state.dirty), and the next get of
 * an output (Initialization Mode or Step Mode), exitInitializationMode or doStep
 * computes them from the values set so far.
 *
 * Visibility: every symbol declared here is FMU_INTERNAL, hidden from the
 * shared library's exports in the C itself, so a binary rebuilt from sources/
 * with any compiler flags exports only the fmi* functions (the core's files are
 * compiled through generated wrappers that push hidden visibility, see
 * twin/fmu/sources.py).
 */
#ifndef TWIN_FMU_MODEL_H
#define TWIN_FMU_MODEL_H

#include <stddef.h>

/* Hidden from the shared library's exports (ELF, Mach-O); a Windows DLL exports only what
 * fmi2Functions.h / fmi3Functions.h mark __declspec(dllexport). */
#if defined(__GNUC__) && !defined(_WIN32) && !defined(__CYGWIN__)
#define FMU_INTERNAL __attribute__((visibility("hidden")))
#else
#define FMU_INTERNAL
#endif

#include "twin_fmu_generated.h" /* FMU_VARIABLE_COUNT, FMU_MODEL_HEADER's fmu_model_state */

typedef enum { FMU_OK = 0, FMU_WARNING = 1, FMU_DISCARD = 2, FMU_ERROR = 3, FMU_FATAL = 4 } fmu_status;
typedef enum { FMU_REAL = 0, FMU_INTEGER = 1, FMU_BOOLEAN = 2 } fmu_type;
typedef enum {
    FMU_PARAMETER = 0, FMU_INPUT = 1, FMU_OUTPUT = 2, FMU_INDEPENDENT = 3
} fmu_causality;
typedef enum {
    FMU_INSTANTIATED = 0, FMU_INITIALIZATION = 1, FMU_STEPPING = 2, FMU_TERMINATED = 3,
    FMU_FAILED = 4
} fmu_phase;

typedef struct fmu_variable {
    const char *name;
    unsigned char type;      /* fmu_type */
    unsigned char causality; /* fmu_causality */
    double start;            /* parameters and inputs; 0 for outputs */
} fmu_variable;

FMU_INTERNAL extern const fmu_variable fmu_variables[FMU_VARIABLE_COUNT];
FMU_INTERNAL extern const char fmu_token[];            /* GUID / instantiation token */
FMU_INTERNAL extern const char fmu_model_identifier[];

/* The log categories of modelDescription.xml (twin/fmu/description.py), as bits. */
enum {
    FMU_LOG_EVENTS = 1, FMU_LOG_WARNING = 2, FMU_LOG_ERROR = 4,
    FMU_LOG_ALL = FMU_LOG_EVENTS | FMU_LOG_WARNING | FMU_LOG_ERROR
};

/* log(env, status, category, message): the importer's logger behind fmi2.c / fmi3.c. */
typedef void (*fmu_logger)(void *env, const char *instance, fmu_status status,
                           const char *category, const char *message);

typedef struct fmu_state {
    double values[FMU_VARIABLE_COUNT];
    double time;            /* current communication point [s] */
    int phase;              /* fmu_phase */
    int dirty;              /* a parameter or input was set since the outputs were computed */
    fmu_model_state model;  /* the model's memory (warm start, status, ...) */
} fmu_state;

typedef struct fmu_instance {
    fmu_state s;
    char *name;
    fmu_logger log;
    void *log_env;
    unsigned categories;    /* FMU_LOG_* bits: the categories logged */
    void *work;             /* the model's scratch (workspaces); not part of the state */
} fmu_instance;

/* --- fmu_common.c ----------------------------------------------------------- */
FMU_INTERNAL fmu_instance *fmu_instantiate(const char *name, const char *token, fmu_logger log,
                                           void *log_env, int logging_on);
FMU_INTERNAL void fmu_free(fmu_instance *inst);
FMU_INTERNAL fmu_status fmu_reset(fmu_instance *inst);
/* fmi2SetDebugLogging / fmi3SetDebugLogging: n = 0 sets every category to on; otherwise
 * on = 1 logs exactly the named categories, on = 0 silences the named ones. */
FMU_INTERNAL fmu_status fmu_set_debug_logging(fmu_instance *inst, int on, size_t n,
                                              const char *const categories[]);
FMU_INTERNAL fmu_status fmu_enter_initialization(fmu_instance *inst, double start_time);
FMU_INTERNAL fmu_status fmu_exit_initialization(fmu_instance *inst);
/* doStep(t, h): refused (FMU_ERROR, logged) unless h > 0 and t is the current time. */
FMU_INTERNAL fmu_status fmu_do_step(fmu_instance *inst, double time, double step);
FMU_INTERNAL fmu_status fmu_terminate(fmu_instance *inst);
/* get/set n values of one type; each vr is checked (range, type, causality). A get of an
 * output computes the outputs first when a parameter or input was set since. */
FMU_INTERNAL fmu_status fmu_get(fmu_instance *inst, const unsigned *vr, size_t n,
                                fmu_type type, double *out);
FMU_INTERNAL fmu_status fmu_set(fmu_instance *inst, const unsigned *vr, size_t n,
                                fmu_type type, const double *in);
/* Log through the importer when the category (logEvents, logStatusWarning,
 * logStatusError) is on. */
FMU_INTERNAL void fmu_log(fmu_instance *inst, fmu_status status, const char *category,
                          const char *format, ...);
/* Log "<function> is not supported by this co-simulation FMU"; FMU_ERROR. */
FMU_INTERNAL fmu_status fmu_unsupported(fmu_instance *inst, const char *function);
/* FMU states: a copy of inst->s */
FMU_INTERNAL fmu_state *fmu_state_new(const fmu_instance *inst);
FMU_INTERNAL fmu_status fmu_state_save(const fmu_instance *inst, fmu_state *state);
FMU_INTERNAL fmu_status fmu_state_restore(fmu_instance *inst, const fmu_state *state);
/* Serialised form: check word (this FMU's build), 64-bit FNV-1a checksum of the state's bytes,
 * then the bytes; deserialising checks all three and that the state is one this FMU made. */
FMU_INTERNAL size_t fmu_state_size(void);
FMU_INTERNAL fmu_status fmu_state_serialize(fmu_instance *inst, const fmu_state *state,
                                            unsigned char *bytes, size_t size);
FMU_INTERNAL fmu_status fmu_state_deserialize(fmu_instance *inst, const unsigned char *bytes,
                                              size_t size, fmu_state **state);

/* --- the model (fmu_optimizer.c or fmu_plant.c) ------------------------------- */
/* Allocate the scratch (inst->work) and set inst->s.model to its start; 0 on success. */
FMU_INTERNAL int fmu_model_new(fmu_instance *inst);
FMU_INTERNAL void fmu_model_free(fmu_instance *inst);
/* Back to the start (after values were reset to their start values). */
FMU_INTERNAL void fmu_model_reset(fmu_instance *inst);
/* Compute the outputs for the current inputs and parameters.
 * time_s: the time the inputs belong to; step_end_s: the time the outputs are for (the
 * end of the step; equal to time_s in Initialization Mode and for a get after a set). */
FMU_INTERNAL fmu_status fmu_model_update(fmu_instance *inst, double time_s, double step_end_s);
/* 1 if a deserialised model state is one this model can have made (flags 0 or 1, codes in
 * range, numbers finite where they are used); 0 otherwise. */
FMU_INTERNAL int fmu_model_state_valid(const fmu_model_state *m);

#endif /* TWIN_FMU_MODEL_H */
