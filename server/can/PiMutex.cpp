#include "can/PiMutex.hpp"

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace dockpilot::can {

PiMutex::PiMutex() {
  pthread_mutexattr_t attr;
  pthread_mutexattr_init(&attr);
  // Without PI support (not on Linux/glibc) it is an ordinary mutex; protocol() tells.
  int rc = pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
  if (rc == 0) rc = pthread_mutex_init(&mutex_, &attr);
  if (rc == 0) {
    protocol_ = PTHREAD_PRIO_INHERIT;
  } else {
    pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_NONE);
    rc = pthread_mutex_init(&mutex_, &attr);
  }
  pthread_mutexattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error(std::string("pthread_mutex_init: ") + std::strerror(rc));
}

PiMutex::~PiMutex() {
  pthread_mutex_destroy(&mutex_);
}

void PiMutex::lock() {
  const int rc = pthread_mutex_lock(&mutex_);
  if (rc != 0) throw std::runtime_error(std::string("pthread_mutex_lock: ") + std::strerror(rc));
}

bool PiMutex::try_lock() {
  return pthread_mutex_trylock(&mutex_) == 0;
}

void PiMutex::unlock() {
  pthread_mutex_unlock(&mutex_);
}

}  // namespace dockpilot::can
