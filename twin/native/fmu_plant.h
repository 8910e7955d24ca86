/*
 * The plant model's memory for fmu_model.h: the parameter problem last logged,
 * so an invalid parameter is logged once (at each change), not at every step.
 */
#ifndef TWIN_FMU_PLANT_H
#define TWIN_FMU_PLANT_H

typedef struct fmu_model_state {
    int problem;    /* 0: parameters valid; 1 + the value reference of a bad one; or
                       PLANT_OVERFLOW + the motion whose accelerations overflow */
    int steps;      /* outputs computed so far */
} fmu_model_state;

#define PLANT_OVERFLOW 1000

#endif /* TWIN_FMU_PLANT_H */
