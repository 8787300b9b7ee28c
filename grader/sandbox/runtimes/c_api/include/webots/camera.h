/* salamander-grader's declarations of part of Webots' camera.h. The salamander has no
 * camera: these are declared so that a controller using one compiles and then fails at
 * link time with a message that names the function ("... is not available in the
 * grader"), instead of a missing header. */

#ifndef WB_CAMERA_H
#define WB_CAMERA_H

#define WB_USING_C_API
#include "types.h"

#ifdef __cplusplus
extern "C" {
#endif

void wb_camera_enable(WbDeviceTag tag, int sampling_period);
void wb_camera_disable(WbDeviceTag tag);
int wb_camera_get_sampling_period(WbDeviceTag tag);
const unsigned char *wb_camera_get_image(WbDeviceTag tag);
int wb_camera_get_width(WbDeviceTag tag);
int wb_camera_get_height(WbDeviceTag tag);
double wb_camera_get_fov(WbDeviceTag tag);

#ifdef __cplusplus
}
#endif

#endif /* WB_CAMERA_H */
