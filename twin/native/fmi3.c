/*
 * FMI 3.0 co-simulation interface over fmu_common.c (see fmu_model.h).
 * The variables are Float64, Int32 and Boolean scalars; model exchange,
 * scheduled execution, event mode and clocks are not supported (fmi3Error
 * with a message; the stubs are in fmi3_stubs.c). States are plain copies;
 * serialisation is supported.
 */
#include <stdlib.h>

#include "fmi3Functions.h"
#include "fmu_model.h"

typedef struct fmi3_env {
    fmi3InstanceEnvironment environment;
    fmi3LogMessageCallback log;
} fmi3_env;

static void logger3(void *env, const char *instance, fmu_status status, const char *category,
                    const char *message)
{
    const fmi3_env *e = (const fmi3_env *)env;
    (void)instance;
    if (e->log)
        e->log(e->environment, (fmi3Status)status, category, message);
}

#define INSTANCE ((fmu_instance *)instance)

#define unsupported(instance, function) ((fmi3Status)fmu_unsupported(INSTANCE, function))

const char *fmi3GetVersion(void) { return fmi3Version; }

fmi3Status fmi3SetDebugLogging(fmi3Instance instance, fmi3Boolean loggingOn, size_t nCategories,
                               const fmi3String categories[])
{
    return (fmi3Status)fmu_set_debug_logging(INSTANCE, loggingOn != fmi3False, nCategories,
                                             (const char *const *)categories);
}

fmi3Instance fmi3InstantiateModelExchange(fmi3String instanceName,
                                          fmi3String instantiationToken,
                                          fmi3String resourcePath, fmi3Boolean visible,
                                          fmi3Boolean loggingOn,
                                          fmi3InstanceEnvironment instanceEnvironment,
                                          fmi3LogMessageCallback logMessage)
{
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible;
    (void)loggingOn;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "this FMU supports co-simulation only, not model exchange");
    return NULL;
}

fmi3Instance fmi3InstantiateCoSimulation(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3Boolean eventModeUsed,
    fmi3Boolean earlyReturnAllowed, const fmi3ValueReference requiredIntermediateVariables[],
    size_t nRequiredIntermediateVariables, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3IntermediateUpdateCallback intermediateUpdate)
{
    fmi3_env *env;
    fmu_instance *inst;
    (void)resourcePath, (void)visible, (void)earlyReturnAllowed;
    (void)requiredIntermediateVariables, (void)nRequiredIntermediateVariables;
    (void)intermediateUpdate;
    if (eventModeUsed) {
        if (logMessage)
            logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                       "this FMU has no event mode (hasEventMode is false)");
        return NULL;
    }
    env = (fmi3_env *)calloc(1, sizeof *env);
    if (!env)
        return NULL;
    env->environment = instanceEnvironment;
    env->log = logMessage;
    inst = fmu_instantiate(instanceName, instantiationToken, logger3, env, loggingOn);
    if (!inst)
        free(env);
    return inst;
}

fmi3Instance fmi3InstantiateScheduledExecution(
    fmi3String instanceName, fmi3String instantiationToken, fmi3String resourcePath,
    fmi3Boolean visible, fmi3Boolean loggingOn, fmi3InstanceEnvironment instanceEnvironment,
    fmi3LogMessageCallback logMessage, fmi3ClockUpdateCallback clockUpdate,
    fmi3LockPreemptionCallback lockPreemption, fmi3UnlockPreemptionCallback unlockPreemption)
{
    (void)instanceName, (void)instantiationToken, (void)resourcePath, (void)visible;
    (void)loggingOn, (void)clockUpdate, (void)lockPreemption, (void)unlockPreemption;
    if (logMessage)
        logMessage(instanceEnvironment, fmi3Error, "logStatusError",
                   "this FMU supports co-simulation only, not scheduled execution");
    return NULL;
}

void fmi3FreeInstance(fmi3Instance instance)
{
    if (!instance)
        return;
    free(INSTANCE->log_env);
    fmu_free(INSTANCE);
}

fmi3Status fmi3EnterInitializationMode(fmi3Instance instance, fmi3Boolean toleranceDefined,
                                       fmi3Float64 tolerance, fmi3Float64 startTime,
                                       fmi3Boolean stopTimeDefined, fmi3Float64 stopTime)
{
    (void)toleranceDefined, (void)tolerance, (void)stopTimeDefined, (void)stopTime;
    return (fmi3Status)fmu_enter_initialization(INSTANCE, startTime);
}

fmi3Status fmi3ExitInitializationMode(fmi3Instance instance)
{
    return (fmi3Status)fmu_exit_initialization(INSTANCE);
}

fmi3Status fmi3EnterEventMode(fmi3Instance instance)
{
    return unsupported(instance, "fmi3EnterEventMode");
}

fmi3Status fmi3Terminate(fmi3Instance instance) { return (fmi3Status)fmu_terminate(INSTANCE); }
fmi3Status fmi3Reset(fmi3Instance instance) { return (fmi3Status)fmu_reset(INSTANCE); }

static fmi3Status sizes_match(fmi3Instance instance, size_t nvr, size_t nValues)
{
    if (nvr == nValues)
        return fmi3OK;
    fmu_log(INSTANCE, FMU_ERROR, "logStatusError",
            "%lu values for %lu value references: every variable is a scalar",
            (unsigned long)nValues, (unsigned long)nvr);
    return fmi3Error;
}

fmi3Status fmi3GetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Float64 values[], size_t nValues)
{
    if (sizes_match(instance, nvr, nValues) != fmi3OK)
        return fmi3Error;
    return (fmi3Status)fmu_get(INSTANCE, vr, nvr, FMU_REAL, values);
}

fmi3Status fmi3SetFloat64(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Float64 values[], size_t nValues)
{
    if (sizes_match(instance, nvr, nValues) != fmi3OK)
        return fmi3Error;
    return (fmi3Status)fmu_set(INSTANCE, vr, nvr, FMU_REAL, values);
}

fmi3Status fmi3GetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        fmi3Int32 values[], size_t nValues)
{
    size_t i;
    if (sizes_match(instance, nvr, nValues) != fmi3OK)
        return fmi3Error;
    for (i = 0; i < nvr; ++i) {
        double v;
        if (fmu_get(INSTANCE, &vr[i], 1, FMU_INTEGER, &v) != FMU_OK)
            return fmi3Error;
        values[i] = (fmi3Int32)v;
    }
    return fmi3OK;
}

fmi3Status fmi3SetInt32(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                        const fmi3Int32 values[], size_t nValues)
{
    size_t i;
    if (sizes_match(instance, nvr, nValues) != fmi3OK)
        return fmi3Error;
    for (i = 0; i < nvr; ++i) {
        double v = (double)values[i];
        if (fmu_set(INSTANCE, &vr[i], 1, FMU_INTEGER, &v) != FMU_OK)
            return fmi3Error;
    }
    return fmi3OK;
}

fmi3Status fmi3GetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          fmi3Boolean values[], size_t nValues)
{
    size_t i;
    if (sizes_match(instance, nvr, nValues) != fmi3OK)
        return fmi3Error;
    for (i = 0; i < nvr; ++i) {
        double v;
        if (fmu_get(INSTANCE, &vr[i], 1, FMU_BOOLEAN, &v) != FMU_OK)
            return fmi3Error;
        values[i] = v != 0.0;
    }
    return fmi3OK;
}

fmi3Status fmi3SetBoolean(fmi3Instance instance, const fmi3ValueReference vr[], size_t nvr,
                          const fmi3Boolean values[], size_t nValues)
{
    size_t i;
    if (sizes_match(instance, nvr, nValues) != fmi3OK)
        return fmi3Error;
    for (i = 0; i < nvr; ++i) {
        double v = values[i] ? 1.0 : 0.0;
        if (fmu_set(INSTANCE, &vr[i], 1, FMU_BOOLEAN, &v) != FMU_OK)
            return fmi3Error;
    }
    return fmi3OK;
}

/* --- FMU states ------------------------------------------------------------------ */
fmi3Status fmi3GetFMUState(fmi3Instance instance, fmi3FMUState *state)
{
    if (*state)
        return (fmi3Status)fmu_state_save(INSTANCE, (fmu_state *)*state);
    *state = fmu_state_new(INSTANCE);
    return *state ? fmi3OK : fmi3Error;
}

fmi3Status fmi3SetFMUState(fmi3Instance instance, fmi3FMUState state)
{
    if (!state)
        return unsupported(instance, "fmi3SetFMUState with a NULL state");
    return (fmi3Status)fmu_state_restore(INSTANCE, (const fmu_state *)state);
}

fmi3Status fmi3FreeFMUState(fmi3Instance instance, fmi3FMUState *state)
{
    (void)instance;
    if (state) {
        free(*state);
        *state = NULL;
    }
    return fmi3OK;
}

fmi3Status fmi3SerializedFMUStateSize(fmi3Instance instance, fmi3FMUState state, size_t *size)
{
    (void)instance, (void)state;
    *size = fmu_state_size();
    return fmi3OK;
}

fmi3Status fmi3SerializeFMUState(fmi3Instance instance, fmi3FMUState state,
                                 fmi3Byte serializedState[], size_t size)
{
    return (fmi3Status)fmu_state_serialize(INSTANCE, (const fmu_state *)state, serializedState,
                                           size);
}

fmi3Status fmi3DeserializeFMUState(fmi3Instance instance, const fmi3Byte serializedState[],
                                   size_t size, fmi3FMUState *state)
{
    return (fmi3Status)fmu_state_deserialize(INSTANCE, serializedState, size,
                                             (fmu_state **)state);
}

/* --- co-simulation ------------------------------------------------------------------ */
fmi3Status fmi3EnterStepMode(fmi3Instance instance)
{
    return unsupported(instance, "fmi3EnterStepMode (no event mode)");
}

fmi3Status fmi3GetOutputDerivatives(fmi3Instance instance, const fmi3ValueReference vr[],
                                    size_t nvr, const fmi3Int32 orders[], fmi3Float64 values[],
                                    size_t nValues)
{
    (void)vr, (void)nvr, (void)orders, (void)values, (void)nValues;
    return unsupported(instance, "fmi3GetOutputDerivatives (maxOutputDerivativeOrder is 0)");
}

fmi3Status fmi3DoStep(fmi3Instance instance, fmi3Float64 currentCommunicationPoint,
                      fmi3Float64 communicationStepSize,
                      fmi3Boolean noSetFMUStatePriorToCurrentPoint,
                      fmi3Boolean *eventHandlingNeeded, fmi3Boolean *terminateSimulation,
                      fmi3Boolean *earlyReturn, fmi3Float64 *lastSuccessfulTime)
{
    fmu_status status;
    (void)noSetFMUStatePriorToCurrentPoint;
    status = fmu_do_step(INSTANCE, currentCommunicationPoint, communicationStepSize);
    if (eventHandlingNeeded)
        *eventHandlingNeeded = fmi3False;
    if (terminateSimulation)
        *terminateSimulation = fmi3False;
    if (earlyReturn)
        *earlyReturn = fmi3False;
    if (lastSuccessfulTime)
        *lastSuccessfulTime = INSTANCE->s.time;
    return (fmi3Status)status;
}

fmi3Status fmi3ActivateModelPartition(fmi3Instance instance, fmi3ValueReference clockReference,
                                      fmi3Float64 activationTime)
{
    (void)clockReference, (void)activationTime;
    return unsupported(instance, "fmi3ActivateModelPartition (no scheduled execution)");
}
