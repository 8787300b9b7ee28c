/* salamander-grader's own declarations of the Webots C API (types.h): the same names,
 * types and values as include/controller/c/webots/types.h of Webots, written for the
 * grader. A controller that compiles against these compiles unchanged in Webots. */

#ifndef WB_TYPES_H
#define WB_TYPES_H

/* There can be a maximum of 65534 devices on a robot (65535 being reserved) */
typedef unsigned short WbDeviceTag; /* identifier of a device; 0: no device */

typedef struct WbImageStructPrivate *WbImageRef;
typedef struct WbMotionStructPrivate *WbMotionRef;
typedef struct WbNodeStructPrivate *WbNodeRef;
typedef struct WbFieldStructPrivate *WbFieldRef;

/* Webots defines "bool" for C controllers this way (not <stdbool.h>) */
#ifndef __cplusplus
#ifndef bool
#define bool char
#endif
#ifndef true
#define true ((bool)1)
#endif
#ifndef false
#define false ((bool)0)
#endif
#ifndef INFINITY
#define INFINITY (1.0 / 0.0)
#endif
#endif

#define WB_ANGULAR 0
typedef enum { WB_ROTATIONAL = 0, WB_LINEAR } WbJointType;

#ifndef WB_DEPRECATED
#if __GNUC__ >= 3
#define WB_DEPRECATED __attribute__((deprecated))
#else
#define WB_DEPRECATED
#endif
#endif

#endif /* WB_TYPES_H */
