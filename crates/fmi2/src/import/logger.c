/*
 * The importer's fmi2CallbackLogger. It is variadic, which stable Rust cannot
 * define, so this shim formats the message and hands it to a non-variadic Rust
 * sink. The sink is found through componentEnvironment: the Rust `Env`
 * (#[repr(C)]) starts with the sink's function pointer.
 *
 * Also the memory callbacks (calloc/free), for FMUs that use them.
 */
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

typedef void (*fmi2_rs_sink)(void *env, const char *instance_name, int status,
                             const char *category, const char *message);

/* The first field of the Rust `Env`. */
struct fmi2_rs_env {
    fmi2_rs_sink sink;
};

/* fmi2Status is an enum; as a variadic function's named parameter it is passed
 * as an int, which this declaration matches. */
void fmi2_rs_import_logger(void *env, const char *instance_name, int status,
                           const char *category, const char *message, ...)
{
    char stack_buf[1024];
    va_list args;
    va_list again;
    int n;
    fmi2_rs_sink sink;

    if (env == NULL) {
        return;
    }
    sink = ((const struct fmi2_rs_env *)env)->sink;
    if (message == NULL) {
        sink(env, instance_name, status, category, NULL);
        return;
    }

    va_start(args, message);
    va_copy(again, args);
    n = vsnprintf(stack_buf, sizeof stack_buf, message, args);
    va_end(args);

    if (n < 0) {
        sink(env, instance_name, status, category,
             "(the FMU logged a message that could not be formatted)");
    } else if ((size_t)n < sizeof stack_buf) {
        sink(env, instance_name, status, category, stack_buf);
    } else {
        size_t size = (size_t)n + 1;
        char *heap_buf = malloc(size);
        if (heap_buf != NULL) {
            vsnprintf(heap_buf, size, message, again);
            sink(env, instance_name, status, category, heap_buf);
            free(heap_buf);
        } else {
            /* Out of memory: pass on the truncated text. */
            sink(env, instance_name, status, category, stack_buf);
        }
    }
    va_end(again);
}

void *fmi2_rs_import_calloc(size_t count, size_t size)
{
    return calloc(count, size);
}

void fmi2_rs_import_free(void *pointer)
{
    free(pointer);
}
