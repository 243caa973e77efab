/* A robozoo bot in C, speaking the bot protocol (JSON lines, version 1; see the README's "Bot
 * protocol"): the same tactic as examples/protocol_bot.py, with just enough JSON reading for the
 * fields it uses. Build and run it with
 *     gcc -O2 -o protocol_bot examples/other-languages/protocol_bot.c -lm
 *     tournament run --bots exec:./protocol_bot,corners,walls
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char line[1 << 20];

/* The number after "key": in [from, to), or fallback (the engine writes compact JSON: no spaces). */
static double num(const char *from, const char *to, const char *key, double fallback) {
    char pat[64];
    snprintf(pat, sizeof pat, "\"%s\":", key);
    const char *p = from ? strstr(from, pat) : NULL;
    if (!p || (to && p >= to)) return fallback;
    return strtod(p + strlen(pat), NULL);
}

static int is(const char *line, const char *type) {      /* the message's "type" */
    char pat[64];
    snprintf(pat, sizeof pat, "\"type\":\"%s\"", type);
    return strstr(line, pat) != NULL;
}

static double normalize(double a) {
    a = fmod(a, 360.0);
    if (a <= -180.0) a += 360.0; else if (a > 180.0) a -= 360.0;
    return a;
}

int main(void) {
    setvbuf(stdout, NULL, _IOLBF, 0);
    printf("{\"type\": \"hello\", \"protocol\": 1, \"name\": \"CBot\", \"version\": \"1.0\", \"advanced\": true}\n");
    double t_heading = 0, t_distance = 0, t_time = -1000;
    int leg = 1;
    while (fgets(line, sizeof line, stdin)) {
        if (is(line, "bye")) return 0;
        if (is(line, "round")) {
            t_time = -1000; leg = 1;
            printf("{\"type\": \"intent\", \"adjust_gun_for_body\": true, \"adjust_radar_for_gun\": true, \"radar_turn\": 1e6}\n");
            continue;
        }
        if (!is(line, "tick")) continue;                          /* death, round_end: no answer */
        const char *st = strstr(line, "\"status\"");
        const char *ev = strstr(line, "\"events\"");
        double heading = num(st, ev, "heading", 0), gun_heading = num(st, ev, "gun_heading", 0);
        double gun_heat = num(st, ev, "gun_heat", 1), time = num(st, ev, "time", 0);
        double dist_left = num(st, ev, "distance_remaining", 0), turn_left = num(st, ev, "turn_remaining", 0);
        const char *scan = ev ? strstr(ev, "ScannedRobotEvent") : NULL;
        if (scan) {
            t_heading = fmod(heading + num(scan, NULL, "bearing", 0) + 360.0, 360.0);
            t_distance = num(scan, NULL, "distance", 0);
            t_time = time;
        }
        if (ev && strstr(ev, "HitWallEvent")) leg = -leg;
        char intent[256];
        int n = snprintf(intent, sizeof intent, "{\"type\": \"intent\", \"radar_turn\": 1e6");
        if (dist_left == 0 && turn_left == 0) {
            leg = -leg;
            n += snprintf(intent + n, sizeof intent - n, ", \"distance\": %g, \"body_turn\": 35", 150.0 * leg);
        }
        if (time - t_time < 10) {
            double gun = normalize(t_heading - gun_heading);
            n += snprintf(intent + n, sizeof intent - n, ", \"gun_turn\": %.6f", gun);
            if (gun_heat == 0 && fabs(gun) < 10)
                n += snprintf(intent + n, sizeof intent - n, ", \"fire_power\": %g",
                              t_distance < 200 ? 3.0 : t_distance < 500 ? 1.5 : 0.8);
        }
        printf("%s}\n", intent);
    }
    return 0;
}
