/* Uses an installed weft: flattens one flat quad (two triangles) exactly. */
#include <weft.h>

#include <stdio.h>
#include <string.h>

int main(void) {
    const double p[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    const uint32_t t[6] = {0, 1, 2, 0, 2, 3};
    weft_mesh *m = NULL;
    weft_solver *s = NULL;
    weft_report r;
    if (strncmp(weft_version(), "0.", 2) != 0 || WEFT_VERSION_MAJOR != 0) return 3;
    if (weft_mesh_new(p, 4, t, 2, &m) != WEFT_OK || weft_solver_new(m, NULL, NULL, &s) != WEFT_OK ||
        weft_solver_flatten(s, &r) != WEFT_OK) {
        fprintf(stderr, "consumer: %s\n", weft_last_error_message());
        return 1;
    }
    weft_solver_free(s);
    weft_mesh_free(m);
    printf("consumer: weft %s, error_avg %g\n", weft_version(), r.error_avg);
    return r.error_avg < 1e-12 ? 0 : 2;
}
