/* Multi-sensor place recognition (placerec). */
// libjpeg's default fatal-error handler ends the process: it prints the
// message and calls exit(). MRPT decodes the JPEG images stored inside
// rawlog records with that default handler (CImage::loadFromStreamAsJPEG),
// so one corrupt embedded image ended placerec-detect on the spot, with
// no error naming the rawlog and no results for the frames before it
// (found by the RawlogRecords fuzz target).
//
// This library defines jpeg_std_error, which the dynamic linker binds in
// place of libjpeg's for every program linked with it: it fills the error
// manager as libjpeg's does, then makes a fatal error throw instead of
// exit. The exception unwinds through libjpeg (built with unwind tables,
// as Debian builds C on x86-64) and MRPT into the rawlog reader, which
// reports the record as corrupt; the decoder is destroyed first, as
// libjpeg allows an error handler to. Callers that install their own handler
// after jpeg_std_error (OpenCV, wxWidgets: setjmp/longjmp) are unaffected.
#include <dlfcn.h>

#include <cstdio>  // jpeglib.h uses FILE without including it
#include <jpeglib.h>
#include <stdexcept>
#include <string>

namespace
{
[[noreturn]] void throwOnFatalJpegError(j_common_ptr cinfo)
{
	char message[JMSG_LENGTH_MAX];
	(*cinfo->err->format_message)(cinfo, message);
	// The caller expected never to return here, so nobody else frees the
	// decoder's memory; libjpeg lets an error handler do it (a destroyed
	// object is safe to destroy again).
	jpeg_destroy(cinfo);
	throw std::runtime_error(std::string("corrupt JPEG image: ") + message);
}

using StdError = jpeg_error_mgr* (*)(jpeg_error_mgr*);

StdError libjpegStdError()
{
	static const StdError real = reinterpret_cast<StdError>(dlsym(RTLD_NEXT, "jpeg_std_error"));
	return real;
}
}  // namespace

extern "C" jpeg_error_mgr* jpeg_std_error(jpeg_error_mgr* err)
{
	const StdError real = libjpegStdError();
	// No libjpeg in the process: nobody can have called this expecting it.
	if (!real) throw std::runtime_error("jpeg_std_error called without libjpeg loaded");
	real(err);
	err->error_exit = throwOnFatalJpegError;
	return err;
}
