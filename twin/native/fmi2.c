/*
 * FMI 2.0 co-simulation interface over fmu_common.c (see fmu_model.h).
 * Model exchange and the asynchronous calls are not supported: they return
 * fmi2Error with a message. States are plain copies; serialisation is supported.
 */
#include <stdlib.h>
#include <string.h>

#include "fmi2Functions.h"
#include "fmu_model.h"

typedef struct fmi2_env {
    fmi2CallbackFunctions callbacks;
} fmi2_env;

static void logger2(void *env, const char *instance, fmu_status status, const char *category,
                    const char *message)
{
    /* the importer's logger treats message as a printf format: double every '%' */
    char escaped[4096];
    size_t i, j = 0;
    const fmi2_env *e = (const fmi2_env *)env;
    if (!e->callbacks.logger)
        return;
    for (i = 0; message[i] && j + 2 < sizeof escaped; ++i) {
        escaped[j++] = message[i];
        if (message[i] == '%')
            escaped[j++] = '%';
    }
    escaped[j] = '\0';
    e->callbacks.logger(e->callbacks.componentEnvironment, instance, (fmi2Status)status, category,
                        escaped);
}

#define INSTANCE ((fmu_instance *)c)

#define unsupported(c, function) ((fmi2Status)fmu_unsupported(INSTANCE, function))

const char *fmi2GetTypesPlatform(void) { return fmi2TypesPlatform; }
const char *fmi2GetVersion(void) { return fmi2Version; }

fmi2Status fmi2SetDebugLogging(fmi2Component c, fmi2Boolean loggingOn, size_t nCategories,
                               const fmi2String categories[])
{
    return (fmi2Status)fmu_set_debug_logging(INSTANCE, loggingOn != fmi2False, nCategories,
                                             (const char *const *)categories);
}

fmi2Component fmi2Instantiate(fmi2String instanceName, fmi2Type fmuType, fmi2String fmuGUID,
                              fmi2String fmuResourceLocation,
                              const fmi2CallbackFunctions *functions, fmi2Boolean visible,
                              fmi2Boolean loggingOn)
{
    fmi2_env *env = (fmi2_env *)calloc(1, sizeof *env);
    fmu_instance *inst;
    (void)fmuResourceLocation, (void)visible;
    if (!env)
        return NULL;
    if (functions)
        env->callbacks = *functions;
    if (fmuType != fmi2CoSimulation) {
        if (env->callbacks.logger)
            env->callbacks.logger(env->callbacks.componentEnvironment, instanceName, fmi2Error,
                                  "logStatusError",
                                  "this FMU supports co-simulation only, not model exchange");
        free(env);
        return NULL;
    }
    inst = fmu_instantiate(instanceName, fmuGUID, logger2, env, loggingOn);
    if (!inst)
        free(env);
    return inst;
}

void fmi2FreeInstance(fmi2Component c)
{
    if (!c)
        return;
    free(INSTANCE->log_env);
    fmu_free(INSTANCE);
}

fmi2Status fmi2SetupExperiment(fmi2Component c, fmi2Boolean toleranceDefined, fmi2Real tolerance,
                               fmi2Real startTime, fmi2Boolean stopTimeDefined,
                               fmi2Real stopTime)
{
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    if (INSTANCE->s.phase != FMU_INSTANTIATED)
        return unsupported(c, "fmi2SetupExperiment after initialization");
    INSTANCE->s.time = startTime;
    return fmi2OK;
}

fmi2Status fmi2EnterInitializationMode(fmi2Component c)
{
    return (fmi2Status)fmu_enter_initialization(INSTANCE, INSTANCE->s.time);
}

fmi2Status fmi2ExitInitializationMode(fmi2Component c)
{
    return (fmi2Status)fmu_exit_initialization(INSTANCE);
}

fmi2Status fmi2Terminate(fmi2Component c) { return (fmi2Status)fmu_terminate(INSTANCE); }
fmi2Status fmi2Reset(fmi2Component c) { return (fmi2Status)fmu_reset(INSTANCE); }

fmi2Status fmi2GetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       fmi2Real value[])
{
    return (fmi2Status)fmu_get(INSTANCE, vr, nvr, FMU_REAL, value);
}

fmi2Status fmi2SetReal(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                       const fmi2Real value[])
{
    return (fmi2Status)fmu_set(INSTANCE, vr, nvr, FMU_REAL, value);
}

static fmi2Status get_ints(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                           int value[], fmu_type type)
{
    size_t i;
    for (i = 0; i < nvr; ++i) {
        double v;
        if (fmu_get(INSTANCE, &vr[i], 1, type, &v) != FMU_OK)
            return fmi2Error;
        value[i] = (int)v;
    }
    return fmi2OK;
}

static fmi2Status set_ints(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                           const int value[], fmu_type type)
{
    size_t i;
    for (i = 0; i < nvr; ++i) {
        double v = (double)value[i];
        if (fmu_set(INSTANCE, &vr[i], 1, type, &v) != FMU_OK)
            return fmi2Error;
    }
    return fmi2OK;
}

fmi2Status fmi2GetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Integer value[])
{
    return get_ints(c, vr, nvr, value, FMU_INTEGER);
}

fmi2Status fmi2SetInteger(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Integer value[])
{
    return set_ints(c, vr, nvr, value, FMU_INTEGER);
}

fmi2Status fmi2GetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          fmi2Boolean value[])
{
    return get_ints(c, vr, nvr, value, FMU_BOOLEAN);
}

fmi2Status fmi2SetBoolean(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                          const fmi2Boolean value[])
{
    return set_ints(c, vr, nvr, value, FMU_BOOLEAN);
}

fmi2Status fmi2GetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         fmi2String value[])
{
    (void)vr, (void)value;
    return nvr ? unsupported(c, "fmi2GetString (the FMU has no String variables)") : fmi2OK;
}

fmi2Status fmi2SetString(fmi2Component c, const fmi2ValueReference vr[], size_t nvr,
                         const fmi2String value[])
{
    (void)vr, (void)value;
    return nvr ? unsupported(c, "fmi2SetString (the FMU has no String variables)") : fmi2OK;
}

fmi2Status fmi2GetFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    if (*state)
        return (fmi2Status)fmu_state_save(INSTANCE, (fmu_state *)*state);
    *state = fmu_state_new(INSTANCE);
    return *state ? fmi2OK : fmi2Error;
}

fmi2Status fmi2SetFMUstate(fmi2Component c, fmi2FMUstate state)
{
    if (!state)
        return unsupported(c, "fmi2SetFMUstate with a NULL state");
    return (fmi2Status)fmu_state_restore(INSTANCE, (const fmu_state *)state);
}

fmi2Status fmi2FreeFMUstate(fmi2Component c, fmi2FMUstate *state)
{
    (void)c;
    if (state) {
        free(*state);
        *state = NULL;
    }
    return fmi2OK;
}

fmi2Status fmi2SerializedFMUstateSize(fmi2Component c, fmi2FMUstate state, size_t *size)
{
    (void)c, (void)state;
    *size = fmu_state_size();
    return fmi2OK;
}

fmi2Status fmi2SerializeFMUstate(fmi2Component c, fmi2FMUstate state, fmi2Byte bytes[],
                                 size_t size)
{
    return (fmi2Status)fmu_state_serialize(INSTANCE, (const fmu_state *)state,
                                           (unsigned char *)bytes, size);
}

fmi2Status fmi2DeSerializeFMUstate(fmi2Component c, const fmi2Byte bytes[], size_t size,
                                   fmi2FMUstate *state)
{
    return (fmi2Status)fmu_state_deserialize(INSTANCE, (const unsigned char *)bytes, size,
                                             (fmu_state **)state);
}

fmi2Status fmi2GetDirectionalDerivative(fmi2Component c, const fmi2ValueReference vUnknown[],
                                        size_t nUnknown, const fmi2ValueReference vKnown[],
                                        size_t nKnown, const fmi2Real dvKnown[],
                                        fmi2Real dvUnknown[])
{
    (void)vUnknown, (void)nUnknown, (void)vKnown, (void)nKnown, (void)dvKnown, (void)dvUnknown;
    return unsupported(c, "fmi2GetDirectionalDerivative");
}

/* --- co-simulation ------------------------------------------------------------ */
fmi2Status fmi2SetRealInputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                       size_t nvr, const fmi2Integer order[],
                                       const fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    return unsupported(c, "fmi2SetRealInputDerivatives (canInterpolateInputs is false)");
}

fmi2Status fmi2GetRealOutputDerivatives(fmi2Component c, const fmi2ValueReference vr[],
                                        size_t nvr, const fmi2Integer order[],
                                        fmi2Real value[])
{
    (void)vr, (void)nvr, (void)order, (void)value;
    return unsupported(c, "fmi2GetRealOutputDerivatives (maxOutputDerivativeOrder is 0)");
}

fmi2Status fmi2DoStep(fmi2Component c, fmi2Real currentCommunicationPoint,
                      fmi2Real communicationStepSize, fmi2Boolean noSetFMUStatePriorToCurrentPoint)
{
    (void)noSetFMUStatePriorToCurrentPoint;
    return (fmi2Status)fmu_do_step(INSTANCE, currentCommunicationPoint, communicationStepSize);
}

fmi2Status fmi2CancelStep(fmi2Component c)
{
    return unsupported(c, "fmi2CancelStep (doStep is synchronous)");
}

fmi2Status fmi2GetStatus(fmi2Component c, const fmi2StatusKind s, fmi2Status *value)
{
    (void)s;
    *value = fmi2OK;
    return unsupported(c, "fmi2GetStatus (doStep is synchronous)");
}

fmi2Status fmi2GetRealStatus(fmi2Component c, const fmi2StatusKind s, fmi2Real *value)
{
    if (s == fmi2LastSuccessfulTime) {
        *value = INSTANCE->s.time;
        return fmi2OK;
    }
    return unsupported(c, "fmi2GetRealStatus other than fmi2LastSuccessfulTime");
}

fmi2Status fmi2GetIntegerStatus(fmi2Component c, const fmi2StatusKind s, fmi2Integer *value)
{
    (void)s, (void)value;
    return unsupported(c, "fmi2GetIntegerStatus");
}

fmi2Status fmi2GetBooleanStatus(fmi2Component c, const fmi2StatusKind s, fmi2Boolean *value)
{
    (void)s;
    *value = fmi2False;
    return unsupported(c, "fmi2GetBooleanStatus");
}

fmi2Status fmi2GetStringStatus(fmi2Component c, const fmi2StatusKind s, fmi2String *value)
{
    (void)s, (void)value;
    return unsupported(c, "fmi2GetStringStatus");
}

/* --- model exchange: not supported ------------------------------------------------- */
fmi2Status fmi2EnterEventMode(fmi2Component c) { return unsupported(c, "fmi2EnterEventMode"); }

fmi2Status fmi2NewDiscreteStates(fmi2Component c, fmi2EventInfo *info)
{
    (void)info;
    return unsupported(c, "fmi2NewDiscreteStates");
}

fmi2Status fmi2EnterContinuousTimeMode(fmi2Component c)
{
    return unsupported(c, "fmi2EnterContinuousTimeMode");
}

fmi2Status fmi2CompletedIntegratorStep(fmi2Component c, fmi2Boolean noSetFMUStatePriorToCurrentPoint,
                                       fmi2Boolean *enterEventMode, fmi2Boolean *terminateSimulation)
{
    (void)noSetFMUStatePriorToCurrentPoint, (void)enterEventMode, (void)terminateSimulation;
    return unsupported(c, "fmi2CompletedIntegratorStep");
}

fmi2Status fmi2SetTime(fmi2Component c, fmi2Real time)
{
    (void)time;
    return unsupported(c, "fmi2SetTime");
}

fmi2Status fmi2SetContinuousStates(fmi2Component c, const fmi2Real x[], size_t nx)
{
    (void)x, (void)nx;
    return unsupported(c, "fmi2SetContinuousStates");
}

fmi2Status fmi2GetDerivatives(fmi2Component c, fmi2Real derivatives[], size_t nx)
{
    (void)derivatives, (void)nx;
    return unsupported(c, "fmi2GetDerivatives");
}

fmi2Status fmi2GetEventIndicators(fmi2Component c, fmi2Real eventIndicators[], size_t ni)
{
    (void)eventIndicators, (void)ni;
    return unsupported(c, "fmi2GetEventIndicators");
}

fmi2Status fmi2GetContinuousStates(fmi2Component c, fmi2Real x[], size_t nx)
{
    (void)x, (void)nx;
    return unsupported(c, "fmi2GetContinuousStates");
}

fmi2Status fmi2GetNominalsOfContinuousStates(fmi2Component c, fmi2Real x_nominal[], size_t nx)
{
    (void)x_nominal, (void)nx;
    return unsupported(c, "fmi2GetNominalsOfContinuousStates");
}
