/* A complete proprio consumer: prints the head and both hands 10 times a second.
 * Build: cc consumer.c $(pkg-config --cflags --libs proprio-shm) -o consumer */
#include <stdio.h>
#include <unistd.h>

#include <proprio/shm.h>

int main(void) {
  char err[256];
  proprio_shm_reader* reader = NULL;
  if (proprio_shm_open(PROPRIO_SHM_DEFAULT_NAME, &reader, err, sizeof err) != PROPRIO_SHM_OK) {
    fprintf(stderr, "%s\n", err); /* e.g. "no shared-memory segment ...: is propriod running?" */
    return 1;
  }
  proprio_shm_frame frame;
  for (int i = 0; i < 50; ++i, usleep(100000)) {
    proprio_shm_status st = proprio_shm_read_latest(reader, &frame);
    if (st == PROPRIO_SHM_CLOSED) st = proprio_shm_reopen(reader); /* daemon restarted */
    if (st != PROPRIO_SHM_OK) { printf("%s\n", proprio_shm_status_string(st)); continue; }
    const float* head = frame.joints[5].position_m;   /* VRM "head" */
    const float* left = frame.joints[9].position_m;   /* "leftHand" */
    const float* right = frame.joints[13].position_m; /* "rightHand" */
    printf("frame %llu head %.2f %.2f %.2f  hands %.2f %.2f %.2f / %.2f %.2f %.2f\n",
           (unsigned long long)frame.frame_number, head[0], head[1], head[2], left[0], left[1],
           left[2], right[0], right[1], right[2]);
  }
  proprio_shm_close(reader);
  return 0;
}
