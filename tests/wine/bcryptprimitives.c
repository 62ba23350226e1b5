/* A stand-in for Windows' bcryptprimitives.dll in the Wine test prefix of
 * tests/windows.rs. Rust's standard library (1.78 and later) gets its random
 * numbers from ProcessPrng in bcryptprimitives.dll, which every Windows since 10
 * has and Wine 8 lacks; this one forwards to BCryptGenRandom, which Wine has.
 * Built by the test with x86_64-w64-mingw32-gcc; never shipped. */
#include <windows.h>
#include <bcrypt.h>

__declspec(dllexport) BOOL WINAPI ProcessPrng(PBYTE data, SIZE_T len)
{
    while (len > 0) {
        ULONG n = len > 0x40000000 ? 0x40000000 : (ULONG)len;
        if (BCryptGenRandom(NULL, data, n, BCRYPT_USE_SYSTEM_PREFERRED_RNG) != 0)
            return FALSE;
        data += n;
        len -= n;
    }
    return TRUE;
}
