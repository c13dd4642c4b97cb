/* A short cable survey through the C API, on synthetic input.
 *
 * The true cable runs straight along north at east 0; the prior route is 100 nodes, 1.2 m
 * apart, 7.5 m to the east of it (the paper's trial offset). A vehicle at 1 m/s turns at
 * once to the tracker's heading command at 10 Hz; a 3 x 3 tile classifier marks the tiles
 * whose centres lie within half a tile width of the cable, and its result arrives one image
 * period (0.5 s) after the image was taken. The initial survey and the follow-up survey back
 * along the route must both end in Done with the route's estimate at mid-route within 1 m of
 * the true cable; the program exits non-zero otherwise.
 *
 * Each frame carries its image time and the navigation's covariance then (1 m^2 per axis,
 * below the configured 3 m observation sigma, so it changes nothing); the step input is
 * zero-initialised, so its navigation reset flag is off. One result is delivered a second
 * time, which the tracker must ignore as a re-delivery (CT_FRAME_DUPLICATE). The vehicle
 * flies the speed the command asks for: cruise, half speed when slow, still when holding.
 *
 * The tracker lives in a static buffer sized by the header's constants: no allocator.
 * The same source runs on the host and on a Cortex-M4F under QEMU (arm/). */
#include "cable_tracking.h"

#include <math.h>
#include <stdio.h>

enum {
    NODES = 100,        /* route nodes */
    OBSERVATIONS = 256, /* stored observations: accepted ones plus the pending run */
    STEPS_PER_IMAGE = 5,
    MAX_STEPS = 6000 /* per survey; one takes a few hundred seconds */
};

static const double SPACING_M = 1.2;      /* node spacing of the prior */
static const double PRIOR_OFFSET_M = 7.5; /* the prior's offset east of the true cable */
static const double DT_S = 0.1;           /* control period */
static const double SPEED_MPS = 1.0;
static const double TOLERANCE_M = 1.0; /* largest accepted mid-route error */

/* The tracker's storage, sized at compile time. */
static _Alignas(CT_TRACKER_ALIGN) unsigned char storage[CT_TRACKER_HEADER_SIZE +
                                                        NODES * CT_TRACKER_NODE_SIZE +
                                                        OBSERVATIONS *
                                                            CT_TRACKER_OBSERVATION_SIZE];
static ct_route_node route[NODES];

static const ct_camera CAMERA = {
    .hfov_rad = 1.04719755f, /* 60 degrees */
    .vfov_rad = 0.80285146f, /* 46 degrees */
    .altitude_m = 2.0f,
    .mount_forward_m = 0.0f,
    .mount_starboard_m = 0.0f,
};

typedef struct {
    unsigned steps;
    double end_time_s;
    int finished;
    double lateral_at_middle_m; /* the estimate's east at mid-route; the cable is at 0 */
    unsigned duplicates;        /* re-delivered results the tracker ignored */
} outcome;

static int check(ct_status status, const char *what) {
    if (status != CT_OK) {
        printf("%s: %s\n", what, ct_status_name(status));
        return 0;
    }
    return 1;
}

/* The synthetic classifier: a tile shows cable when its centre lies within half a tile
 * width of the true cable (the line east = 0). Tile centres as the library computes them:
 * row 0 is the most forward, column 0 the most to port. */
static void classify(const ct_pose *pose, double time_s, ct_frame *frame) {
    const double width_m = 2.0 * CAMERA.altitude_m * tan(0.5 * CAMERA.hfov_rad);
    const double height_m = 2.0 * CAMERA.altitude_m * tan(0.5 * CAMERA.vfov_rad);
    const double n = CT_TILE_GRID_SIZE;
    const double c = cos(pose->heading_rad), s = sin(pose->heading_rad);
    /* Zero-initialised: every optional field is off until set. */
    *frame = (ct_frame){0};
    frame->pose_at_image = *pose;
    frame->has_image_time = 1;
    frame->image_time_s = time_s;
    frame->has_nav_covariance = 1;
    frame->nav_covariance_m2[0][0] = 1.0;
    frame->nav_covariance_m2[1][1] = 1.0;
    for (int row = 0; row < CT_TILE_GRID_SIZE; row++) {
        for (int col = 0; col < CT_TILE_GRID_SIZE; col++) {
            const double forward = (0.5 * n - row - 0.5) * (height_m / n);
            const double starboard = (col - 0.5 * n + 0.5) * (width_m / n);
            const double east = pose->east_m + forward * s + starboard * c;
            frame->tiles[row][col] = fabs(east) < 0.5 * (width_m / n);
        }
    }
}

/* The estimate's east at the route's middle node. */
static int lateral_at_middle(const ct_tracker *tracker, double *east_m) {
    size_t n = 0;
    if (!check(ct_tracker_route(tracker, route, NODES, &n), "route")) {
        return 0;
    }
    *east_m = route[n / 2].estimate.east_m;
    return 1;
}

/* Flies one survey from just before its start until Done (or the step limit). */
static int survey(ct_tracker *tracker, double start_time_s, int northwards, outcome *out) {
    ct_pose pose = {
        .north_m = northwards ? -2.0 : SPACING_M * (NODES - 1) + 2.0,
        .east_m = PRIOR_OFFSET_M,
        .heading_rad = northwards ? 0.0 : 3.14159265358979,
    };
    ct_frame pending;
    ct_frame arrived;
    int has_pending = 0;
    *out = (outcome){0};
    for (unsigned step = 0; step < MAX_STEPS; step++) {
        const double time_s = start_time_s + step * DT_S;
        const ct_frame *frame = NULL;
        /* An image is taken every STEPS_PER_IMAGE steps; its tiles arrive one image later. */
        if (step % STEPS_PER_IMAGE == 0) {
            if (has_pending) {
                arrived = pending;
                frame = &arrived;
            }
            classify(&pose, time_s, &pending);
            has_pending = 1;
        } else if (step == 10 * STEPS_PER_IMAGE + 1) {
            frame = &arrived; /* the last result again: a re-delivery */
        }
        ct_step_input input = {0};
        input.time_s = time_s;
        input.pose = pose;
        ct_command command;
        if (!check(ct_tracker_step_input(tracker, &input, frame, &command), "step")) {
            return 0;
        }
        ct_report report;
        if (!check(ct_tracker_last_report(tracker, &report), "report")) {
            return 0;
        }
        out->duplicates += report.frame_refused == CT_FRAME_DUPLICATE;
        out->steps = step + 1;
        out->end_time_s = time_s;
        if (command.mode == CT_MODE_DONE) {
            out->finished = 1;
            break;
        }
        /* Heading follows the command at once; the speed is the one asked for. */
        const double speed_mps = command.speed == CT_SPEED_HOLD   ? 0.0
                                 : command.speed == CT_SPEED_SLOW ? 0.5 * SPEED_MPS
                                                                  : SPEED_MPS;
        pose.heading_rad = command.heading_rad;
        pose.north_m += speed_mps * DT_S * cos(command.heading_rad);
        pose.east_m += speed_mps * DT_S * sin(command.heading_rad);
    }
    return lateral_at_middle(tracker, &out->lateral_at_middle_m);
}

static int show(const char *name, const outcome *o) {
    const int good =
        o->finished && fabs(o->lateral_at_middle_m) < TOLERANCE_M && o->duplicates == 1;
    printf("%s: %u steps (to %.1f s), finished %s, route at mid-route %.3f m east "
           "(true cable 0.000 m, prior %.3f m), %u re-delivered result ignored\n",
           name, o->steps, o->end_time_s, o->finished ? "yes" : "no", o->lateral_at_middle_m,
           PRIOR_OFFSET_M, o->duplicates);
    return good;
}

int main(void) {
    ct_point prior[NODES];
    for (int i = 0; i < NODES; i++) {
        prior[i] = (ct_point){.north_m = SPACING_M * i, .east_m = PRIOR_OFFSET_M};
    }
    const size_t needed = ct_tracker_storage_size(NODES, OBSERVATIONS);
    /* unsigned long rather than %zu: newlib as Debian builds it has no C99 formats. */
    printf("storage: %lu bytes (header %lu + %d nodes x %lu + %d observations x %lu), "
           "align %lu\n",
           (unsigned long)needed, (unsigned long)CT_TRACKER_HEADER_SIZE, NODES,
           (unsigned long)CT_TRACKER_NODE_SIZE, OBSERVATIONS,
           (unsigned long)CT_TRACKER_OBSERVATION_SIZE,
           (unsigned long)ct_tracker_storage_align());
    if (needed != sizeof storage) {
        printf("FAIL: the header's constants give %lu bytes\n", (unsigned long)sizeof storage);
        return 1;
    }

    ct_settings settings;
    if (!check(ct_settings_paper_trial(&CAMERA, &settings), "settings")) {
        return 1;
    }
    ct_tracker *tracker = NULL;
    /* A bad setting is refused with a status that names it. */
    ct_settings bad = settings;
    bad.waypoint_distance_m = 0.0;
    const ct_status refused = ct_tracker_new(storage, sizeof storage, &bad, prior, NODES,
                                             OBSERVATIONS, &tracker);
    printf("waypoint_distance_m = 0 refused: %s\n", ct_status_name(refused));
    if (refused != CT_INVALID_WAYPOINT_DISTANCE || tracker != NULL) {
        printf("FAIL: expected CT_INVALID_WAYPOINT_DISTANCE and no tracker\n");
        return 1;
    }

    if (!check(ct_tracker_new(storage, sizeof storage, &settings, prior, NODES, OBSERVATIONS,
                              &tracker),
               "tracker")) {
        return 1;
    }
    outcome first, second;
    if (!survey(tracker, 0.0, 1, &first)) {
        return 1;
    }
    int pass = show("initial survey", &first);
    ct_report report;
    if (check(ct_tracker_last_report(tracker, &report), "report")) {
        printf("  last report: mode %u, route updated %u\n", (unsigned)report.command.mode,
               (unsigned)report.route_updated);
    }
    if (!check(ct_tracker_start_follow_up(tracker), "follow-up")) {
        return 1;
    }
    /* The follow-up goes on in the same time line: the tracker refuses a time that runs back. */
    if (!survey(tracker, first.end_time_s + DT_S, 0, &second)) {
        return 1;
    }
    pass = show("follow-up survey", &second) && pass;
    uint32_t mode = 0;
    pass = check(ct_tracker_mode(tracker, &mode), "mode") && mode == CT_MODE_DONE && pass;
    printf("C survey: %s\n", pass ? "PASS" : "FAIL");
    return pass ? 0 : 1;
}
